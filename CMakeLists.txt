cmake_minimum_required(VERSION 3.25)
project(trailswarm VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)

option(TRAILSWARM_BUILD_TESTS "Build the GoogleTest suite" ON)
option(TRAILSWARM_BUILD_BENCH "Build the Google Benchmark suite" ON)
option(TRAILSWARM_WITH_OPENCV_CONTRIB
  "Build the eval's OpenCV saliency baselines when contrib's saliency module is found" ON)
# The default suits a checkout with the data beside it; docs/data.md says how to point it (or the
# environment variable of the same name) at a copy elsewhere.
set(TRAILSWARM_DATA_DIR "${CMAKE_CURRENT_SOURCE_DIR}/../shared/data" CACHE PATH
    "Real trail data (ycor/, orfd_sequence/, redtail/; docs/data.md); tests skip when absent")

# The one version, project(VERSION) above, with the git commit when built from a checkout: what
# trailswarm::version(), `trailswarm --version` and the Python module's __version__ report.
include(version)
find_package(Git QUIET)
trailswarm_version(TRAILSWARM_VERSION_STRING ${PROJECT_VERSION} ${CMAKE_CURRENT_SOURCE_DIR}
  "${GIT_EXECUTABLE}")
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
  ${TRAILSWARM_VERSION_STRING_DEPENDS})  # a new commit configures again
message(STATUS "trailswarm ${TRAILSWARM_VERSION_STRING}")

set(opencv_optional "")
if(TRAILSWARM_WITH_OPENCV_CONTRIB)
  set(opencv_optional saliency)  # libopencv-contrib-dev: only the eval's opencv-sr and opencv-fg
endif()
find_package(OpenCVModules REQUIRED COMPONENTS core imgproc imgcodecs videoio
  OPTIONAL_COMPONENTS ${opencv_optional})
find_package(TBB REQUIRED)
find_package(hwy REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Threads REQUIRED)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(CLI11 2.1 REQUIRED)

# fp-contract=off: no fused multiply-add contraction, so results are bit-identical across
# compilers, flags and SIMD targets.
add_compile_options(-Wall -Wextra -Wpedantic -ffp-contract=off)

# The engine library: core types, stateless kernels and the pipeline stages.
add_library(trailswarm
  core/config.cpp
  core/config_text.cpp
  core/staged_file.cpp
  core/threads.cpp
  core/trace.cpp
  core/version.cpp
  kernels/map_kernels.cpp
  kernels/field_kernels.cpp
  kernels/philox.cpp
  kernels/walk_kernels.cpp
  kernels/resample_kernels.cpp
  kernels/trail_kernels.cpp
  kernels/simd.cpp
  pipeline/conspicuity.cpp
  pipeline/appearance.cpp
  pipeline/ego_mask.cpp
  pipeline/motion.cpp
  pipeline/homography_fit.cpp
  pipeline/swarm.cpp
  pipeline/reference_swarm.cpp
  pipeline/field.cpp
  pipeline/blob.cpp
  pipeline/trail_model.cpp
  pipeline/detector.cpp
  pipeline/stream.cpp)
# The public headers live in include/trailswarm/ (<trailswarm/...>); the source root, for the
# internal "core/...", "kernels/..." and "pipeline/..." headers, is on the include path of the
# build tree only (the tools, tests, benchmarks and Python module use them).
target_include_directories(trailswarm PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>)
# Users get C++20, the language of the API's examples ({.max_in_flight = 3}); the public headers
# alone compile as C++17.
target_compile_features(trailswarm PUBLIC cxx_std_20)
# Highway's scalar target in every build, so TRAILSWARM_SIMD=scalar and the identity tests have it:
# by default Highway leaves out targets below the compiler's baseline, which on arm64 is NEON.
target_compile_definitions(trailswarm PRIVATE HWY_COMPILE_ALL_ATTAINABLE)
# On this one file only, so that a new commit recompiles nothing else.
set_source_files_properties(core/version.cpp PROPERTIES
  COMPILE_DEFINITIONS "TRAILSWARM_VERSION_STRING=\"${TRAILSWARM_VERSION_STRING}\"")
# The public headers use OpenCV's core (cv::Mat) and threads (the stream); the rest is only
# linked: imgproc, imgcodecs (the ego-vehicle mask is read from its file, frame.ego_mask), oneTBB
# and Highway.
target_link_libraries(trailswarm PUBLIC OpenCV::core Threads::Threads)
target_link_libraries(trailswarm PRIVATE OpenCV::imgproc OpenCV::imgcodecs TBB::tbb hwy::hwy)
# Header-only, not part of the interface: fixed-size matrices inside the motion estimator, and the
# trace's JSON.
target_link_libraries(trailswarm PRIVATE $<BUILD_INTERFACE:Eigen3::Eigen>
  $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>)

# Helpers shared by the command line, the tests and the benchmarks: input sources, the demo
# sequence generator, the overlay renderer and the success metric (tools/success_metric.*).
add_library(trailswarm_tools
  tools/demo_sequence.cpp
  tools/frame_source.cpp
  tools/overlay.cpp
  tools/success_metric.cpp
  tools/frame_rows.cpp
  tools/interrupt.cpp
  tools/progress.cpp
  tools/run_outputs.cpp
  tools/snapshot.cpp
  tools/run_session.cpp
  tools/video_writer.cpp
  tools/cli.cpp
  tools/commands.cpp
  tools/command_run.cpp
  tools/command_bench.cpp
  tools/command_eval.cpp
  tools/eval/sway.cpp
  tools/eval/side.cpp
  tools/eval/dataset.cpp
  tools/eval/evaluate.cpp
  tools/eval/report.cpp
  tools/eval/gallery.cpp)
target_link_libraries(trailswarm_tools PUBLIC trailswarm OpenCV::imgproc OpenCV::imgcodecs
  OpenCV::videoio TBB::tbb nlohmann_json::nlohmann_json CLI11::CLI11)
if(OpenCVModules_saliency_FOUND)
  target_link_libraries(trailswarm_tools PUBLIC OpenCV::saliency)
  target_compile_definitions(trailswarm_tools PUBLIC TRAILSWARM_HAVE_OPENCV_SALIENCY)
else()
  message(STATUS "OpenCV contrib's saliency module not used: the eval's opencv-sr and opencv-fg "
    "baselines are not built (libopencv-contrib-dev, -DTRAILSWARM_WITH_OPENCV_CONTRIB=ON)")
endif()

add_executable(trailswarm_cli tools/trailswarm_main.cpp)
set_target_properties(trailswarm_cli PROPERTIES OUTPUT_NAME trailswarm)
target_link_libraries(trailswarm_cli PRIVATE trailswarm_tools)

if(TRAILSWARM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(TRAILSWARM_BUILD_BENCH)
  add_subdirectory(bench)
endif()

# ---------------------------------------------------------------------------------------------
# Embedding: install rules, CMake package and pkg-config file, Python bindings, example test.
# `cmake --install` puts the public headers (include/trailswarm/: <trailswarm/trailswarm.hpp>
# and the five it includes) under include/trailswarm/, the library, the trailswarm tool,
# lib/cmake/trailswarm/ and lib/pkgconfig/trailswarm.pc. No internal header is installed.
# ---------------------------------------------------------------------------------------------
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
# The package config finds the OpenCV modules the library links, no others.
set(TRAILSWARM_OPENCV_MODULES core imgproc imgcodecs)
set(TRAILSWARM_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/trailswarm)

# Static libraries that may end up in a shared object (the Python module, a user's plugin).
set_target_properties(trailswarm trailswarm_tools PROPERTIES POSITION_INDEPENDENT_CODE ON)
# Users of the installed package get <prefix>/include only: <trailswarm/...>, nothing bare.
target_include_directories(trailswarm PUBLIC $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)

install(TARGETS trailswarm EXPORT trailswarmTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS trailswarm_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/trailswarm DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

# The package config and trailswarm.pc name the library's dependencies, read from its links.
get_target_property(trailswarm_links trailswarm LINK_LIBRARIES)
set(TRAILSWARM_FIND_DEPENDENCIES "find_dependency(TBB)\nfind_dependency(Threads)")
set(TRAILSWARM_PC_REQUIRES tbb)
if("hwy::hwy" IN_LIST trailswarm_links)
  string(APPEND TRAILSWARM_FIND_DEPENDENCIES "\nfind_dependency(hwy)")
  string(APPEND TRAILSWARM_PC_REQUIRES " libhwy")
endif()
set(TRAILSWARM_OPENCV_LIBS "")
foreach(lib IN LISTS trailswarm_links)
  if(lib MATCHES "^OpenCV::(.+)$")
    string(APPEND TRAILSWARM_OPENCV_LIBS " -lopencv_${CMAKE_MATCH_1}")
  endif()
endforeach()

install(EXPORT trailswarmTargets NAMESPACE trailswarm:: DESTINATION ${TRAILSWARM_CMAKE_DIR})
configure_package_config_file(cmake/trailswarmConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/trailswarmConfig.cmake INSTALL_DESTINATION ${TRAILSWARM_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/trailswarmConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/trailswarmConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/trailswarmConfigVersion.cmake cmake/FindOpenCVModules.cmake
  DESTINATION ${TRAILSWARM_CMAKE_DIR})
# relocatable: the prefix is found from the .pc file's own place
file(RELATIVE_PATH TRAILSWARM_PC_PREFIX /${CMAKE_INSTALL_LIBDIR}/pkgconfig /)
# OpenCV's headers where the package's users have them: a cross build finds them in its sysroot.
set(TRAILSWARM_PC_OPENCV_INCLUDE_DIR ${OpenCV_INCLUDE_DIR})
if(CMAKE_SYSROOT)
  file(RELATIVE_PATH TRAILSWARM_PC_OPENCV_INCLUDE_DIR ${CMAKE_SYSROOT} ${OpenCV_INCLUDE_DIR})
  string(PREPEND TRAILSWARM_PC_OPENCV_INCLUDE_DIR /)
endif()
configure_file(cmake/trailswarm.pc.in ${CMAKE_CURRENT_BINARY_DIR}/trailswarm.pc @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/trailswarm.pc
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)

add_subdirectory(python)
install(FILES LICENSE DESTINATION ${CMAKE_INSTALL_DOCDIR} RENAME copyright)
install(FILES CHANGELOG.md DESTINATION ${CMAKE_INSTALL_DOCDIR})
include(debian_package)

if(TRAILSWARM_BUILD_TESTS)
  # Installs into a scratch prefix, then configures, builds and runs examples/ against it
  # (and imports the installed Python module).
  add_test(NAME install_consumer COMMAND ${CMAKE_COMMAND}
    -DBUILD_DIR=${CMAKE_CURRENT_BINARY_DIR} -DEXAMPLE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/examples
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/install_consumer -DGENERATOR=${CMAKE_GENERATOR}
    -DCXX=${CMAKE_CXX_COMPILER}
    "-DPYTHON=$<$<TARGET_EXISTS:trailswarm_python>:${Python3_EXECUTABLE}>"
    "-DPYTHON_DIR=$<$<TARGET_EXISTS:trailswarm_python>:${TRAILSWARM_PYTHON_INSTALL_DIR}>"
    -P ${CMAKE_CURRENT_SOURCE_DIR}/examples/test_consumer.cmake)
  set_tests_properties(install_consumer PROPERTIES TIMEOUT 300)
  # The version the command line prints, with or without a git checkout (tests/check_version.cmake).
  add_test(NAME version COMMAND ${CMAKE_COMMAND} -DCLI=$<TARGET_FILE:trailswarm_cli>
    -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR} -DRELEASE=${PROJECT_VERSION} "-DGIT=${GIT_EXECUTABLE}"
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/check_version
    -P ${CMAKE_CURRENT_SOURCE_DIR}/tests/check_version.cmake)
  # docs/api.md must show the examples as they are.
  set(examples ${CMAKE_CURRENT_SOURCE_DIR}/examples/trail_overlay.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/examples/trail_stream.cpp)
  add_test(NAME docs_api_examples COMMAND ${CMAKE_COMMAND}
    -DDOC=${CMAKE_CURRENT_SOURCE_DIR}/docs/api.md "-DEXAMPLES=${examples}"
    -P ${CMAKE_CURRENT_SOURCE_DIR}/docs/check_api_examples.cmake)
  # docs/config.md must equal `trailswarm config --markdown`.
  add_test(NAME docs_config_md COMMAND ${CMAKE_COMMAND} -DCLI=$<TARGET_FILE:trailswarm_cli>
    -DDOC=${CMAKE_CURRENT_SOURCE_DIR}/docs/config.md
    -P ${CMAKE_CURRENT_SOURCE_DIR}/docs/check_config_md.cmake)
endif()
