# Debian ships OpenCV's CMake package config only in the libopencv-dev meta package, which pulls
# in every module. We install just the modules we use, so find them directly and expose one
# imported target per module: OpenCV::<module>. OPTIONAL_COMPONENTS that are missing set
# OpenCVModules_<module>_FOUND to FALSE instead of failing.
find_path(OpenCV_INCLUDE_DIR opencv2/core.hpp PATH_SUFFIXES opencv4 REQUIRED)
foreach(module IN LISTS OpenCVModules_FIND_COMPONENTS)
  find_library(OpenCV_${module}_LIBRARY opencv_${module})
  set(OpenCVModules_${module}_FOUND FALSE)
  if(NOT OpenCV_${module}_LIBRARY)
    if(OpenCVModules_FIND_REQUIRED_${module})
      message(FATAL_ERROR "OpenCV module '${module}' not found: run scripts/install-deps.sh")
    endif()
    continue()
  endif()
  set(OpenCVModules_${module}_FOUND TRUE)
  if(NOT TARGET OpenCV::${module})
    add_library(OpenCV::${module} UNKNOWN IMPORTED)
    set_target_properties(OpenCV::${module} PROPERTIES
      IMPORTED_LOCATION "${OpenCV_${module}_LIBRARY}"
      INTERFACE_INCLUDE_DIRECTORIES "${OpenCV_INCLUDE_DIR}")
  endif()
endforeach()
set(OpenCVModules_FOUND TRUE)
