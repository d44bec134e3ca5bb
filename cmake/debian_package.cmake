# The Debian package (scripts/package.sh): `cpack -G DEB` in a build configured with
# -DTRAILSWARM_DEB_PACKAGE=ON -DCMAKE_INSTALL_PREFIX=/usr (so GNUInstallDirs picks the multiarch
# lib/<triplet> directories) and the Python module in lib/python3/dist-packages.
#
# Its dependencies are computed, never typed: dpkg-shlibdeps (CPACK_DEBIAN_PACKAGE_SHLIBDEPS) reads
# the libraries the command line and the Python module load; the development packages the
# installed C++ package needs (the static library's link interface and headers, as the package
# config and trailswarm.pc name them) are the Debian packages that own the files this build
# found; the Python module needs the Python minor version it was built for and the package that
# owns NumPy's headers. Cross builds ask a sysroot's package database through DPKG_ADMINDIR, as
# scripts/package.sh sets it.
option(TRAILSWARM_DEB_PACKAGE "Compute the Debian package's dependencies (scripts/package.sh)" OFF)

# The Debian packages owning the files, comma-separated, in <out>.
function(trailswarm_owning_packages out)
  find_program(DPKG_QUERY dpkg-query REQUIRED)
  set(packages "")
  foreach(file IN LISTS ARGN)
    execute_process(COMMAND ${DPKG_QUERY} --search ${file} RESULT_VARIABLE code
      OUTPUT_VARIABLE owner ERROR_VARIABLE error OUTPUT_STRIP_TRAILING_WHITESPACE)
    if(NOT code EQUAL 0 OR NOT owner MATCHES "^([a-z0-9][a-z0-9+.-]+)(:[a-z0-9]+)?: ")
      message(FATAL_ERROR "no Debian package owns ${file}, which the package's users need: "
        "install it from Debian's packages (scripts/install-deps.sh)\n${error}")
    endif()
    list(APPEND packages ${CMAKE_MATCH_1})
  endforeach()
  list(REMOVE_DUPLICATES packages)
  list(JOIN packages ", " packages)
  set(${out} "${packages}" PARENT_SCOPE)
endfunction()

set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME trailswarm)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(TRAILSWARM_PACKAGE_MAINTAINER "trailswarm developers <maintainers@users.noreply.trailswarm.example>"
  CACHE STRING "The Debian package's Maintainer field")
set(CPACK_PACKAGE_CONTACT ${TRAILSWARM_PACKAGE_MAINTAINER})
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "real-time natural-trail detection for a robot's camera")
# CPack writes the summary as the first line and indents these lines below it.
set(CPACK_DEBIAN_PACKAGE_DESCRIPTION "The adaptive swarm-based trail detector of Santana, \
Correia et al. (ECAL 2011): conspicuity maps, a swarm of p-ants laying pheromone, a \
motion-compensated dynamic neural field and an online colour model of the trail.

The trailswarm command line, the C++ library (static, with its public headers, CMake package and \
pkg-config file) and the Python module.")
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)  # trailswarm_<version>_<architecture>.deb
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_STRIP_FILES ON)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
if(CMAKE_SYSROOT)  # where dpkg-shlibdeps finds the libraries the binaries load
  set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS_PRIVATE_DIRS ${CMAKE_SYSROOT}/usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}
    ${CMAKE_SYSROOT}/lib/${CMAKE_LIBRARY_ARCHITECTURE})
endif()
if(CMAKE_CROSSCOMPILING)  # else CPack asks dpkg, which would answer the build machine's
  if(CMAKE_SYSTEM_PROCESSOR STREQUAL aarch64)
    set(CPACK_DEBIAN_PACKAGE_ARCHITECTURE arm64)
  else()
    set(CPACK_DEBIAN_PACKAGE_ARCHITECTURE ${CMAKE_SYSTEM_PROCESSOR})
  endif()
endif()
if(TRAILSWARM_DEB_PACKAGE)
  if(NOT CMAKE_INSTALL_PREFIX STREQUAL "/usr")
    message(FATAL_ERROR "TRAILSWARM_DEB_PACKAGE needs -DCMAKE_INSTALL_PREFIX=/usr")
  endif()
  set(dev_files ${TBB_DIR}/TBBConfig.cmake)
  foreach(module IN LISTS TRAILSWARM_OPENCV_MODULES)
    list(APPEND dev_files ${OpenCV_${module}_LIBRARY})
  endforeach()
  if(TRAILSWARM_FIND_DEPENDENCIES MATCHES "hwy")
    list(APPEND dev_files ${hwy_DIR}/hwy-config.cmake)
  endif()
  trailswarm_owning_packages(depends ${dev_files})
  if(TARGET trailswarm_python)
    trailswarm_owning_packages(numpy ${TRAILSWARM_NUMPY_HEADER})
    list(GET TRAILSWARM_PYTHON_VERSION 0 major)
    list(GET TRAILSWARM_PYTHON_VERSION 1 minor)
    math(EXPR next "${minor} + 1")
    string(APPEND depends ", python3 (>= ${major}.${minor}~), python3 (<< ${major}.${next}~), "
      "${numpy}")
  endif()
  set(CPACK_DEBIAN_PACKAGE_DEPENDS ${depends})  # CPack adds dpkg-shlibdeps' to these
  message(STATUS "Debian package: depends on ${depends} and the shared libraries' packages")
endif()
include(CPack)
