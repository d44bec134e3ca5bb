# libFuzzer targets (clang only), built as their own project on top of the engine:
#   cmake -S fuzz -B build-fuzz -G Ninja -DCMAKE_CXX_COMPILER=clang++-14
#   cmake --build build-fuzz && build-fuzz/fuzz_config fuzz/corpus/config
# Everything, the engine included, is built with ASan + UBSan and coverage instrumentation.
cmake_minimum_required(VERSION 3.25)
project(trailswarm_fuzz LANGUAGES CXX)
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "the fuzz targets need clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++-14")
endif()
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()
set(CMAKE_CXX_FLAGS_RELWITHDEBINFO "-O1 -g")
set(CMAKE_CXX_STANDARD 20)  # the fuzz targets include the engine's headers, as the engine does
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(TRAILSWARM_BUILD_TESTS OFF CACHE BOOL "" FORCE)
set(TRAILSWARM_BUILD_BENCH OFF CACHE BOOL "" FORCE)
set(TRAILSWARM_BUILD_PYTHON OFF CACHE BOOL "" FORCE)
add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
                    -fno-omit-frame-pointer)
add_link_options(-fsanitize=address,undefined)
add_subdirectory(.. trailswarm EXCLUDE_FROM_ALL)

foreach(target fuzz_config fuzz_detector)
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE trailswarm)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
endforeach()
