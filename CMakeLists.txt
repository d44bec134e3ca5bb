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
set(TRAILSWARM_DATA_DIR "${CMAKE_CURRENT_SOURCE_DIR}/../shared/data" CACHE PATH
    "Real trail data (ycor/, orfd_sequence/); tests skip when absent")

find_package(OpenCVModules REQUIRED COMPONENTS core imgproc imgcodecs videoio video calib3d features2d)
find_package(TBB REQUIRED)
find_package(hwy REQUIRED)
find_package(Threads REQUIRED)

# fp-contract=off: no fused multiply-add contraction, so results are bit-identical across
# compilers, flags and SIMD targets.
add_compile_options(-Wall -Wextra -Wpedantic -ffp-contract=off)

# The engine library: core types, stateless kernels and the pipeline stages.
add_library(trailswarm
  core/config.cpp
  core/rng.cpp
  core/threads.cpp
  kernels/map_kernels.cpp
  kernels/field_kernels.cpp
  pipeline/conspicuity.cpp
  pipeline/appearance.cpp
  pipeline/motion.cpp
  pipeline/swarm.cpp
  pipeline/reference_swarm.cpp
  pipeline/field.cpp
  pipeline/blob.cpp
  pipeline/detector.cpp)
target_include_directories(trailswarm PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(trailswarm PUBLIC OpenCV::core OpenCV::imgproc OpenCV::video OpenCV::calib3d
  OpenCV::features2d TBB::tbb hwy::hwy Threads::Threads)

# Helpers shared by the command line, the tests and the benchmarks: input sources, the demo
# sequence generator, the overlay renderer and the success metric.
add_library(trailswarm_tools
  tools/demo_sequence.cpp
  tools/frame_source.cpp
  tools/overlay.cpp
  tools/evaluation.cpp
  tools/run_session.cpp
  tools/cli.cpp
  tools/command_run.cpp)
target_link_libraries(trailswarm_tools PUBLIC trailswarm OpenCV::imgcodecs OpenCV::videoio)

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
