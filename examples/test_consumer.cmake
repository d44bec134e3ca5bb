# ctest install_consumer: installs the build tree into a scratch prefix, checks that only the
# public headers are installed, then builds and runs a probe (with find_package(trailswarm) and
# with pkg-config) and examples/ against it.
# Arguments: BUILD_DIR, EXAMPLE_DIR, WORK_DIR, GENERATOR, CXX; PYTHON and PYTHON_DIR (relative
# to the prefix) when the Python module is built.
cmake_minimum_required(VERSION 3.25)
set(prefix ${WORK_DIR}/prefix)
file(REMOVE_RECURSE ${WORK_DIR})

function(run)
  execute_process(COMMAND ${ARGV} RESULT_VARIABLE code OUTPUT_VARIABLE out ERROR_VARIABLE out)
  if(NOT code EQUAL 0)
    message(FATAL_ERROR "failed (${code}): ${ARGV}\n${out}")
  endif()
endfunction()

run(${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix})
foreach(file bin/trailswarm lib/cmake/trailswarm/trailswarmConfig.cmake
    lib/cmake/trailswarm/FindOpenCVModules.cmake lib/pkgconfig/trailswarm.pc)
  if(NOT EXISTS ${prefix}/${file})
    message(FATAL_ERROR "not installed: ${file}")
  endif()
endforeach()
# The headers installed are exactly the public API: no kernels, no stages, no test oracle.
set(public_headers config.hpp detector.hpp stream.hpp threads.hpp trailswarm.hpp types.hpp
  version.hpp)
file(GLOB_RECURSE installed RELATIVE ${prefix}/include ${prefix}/include/*)
list(TRANSFORM public_headers PREPEND trailswarm/ OUTPUT_VARIABLE expected)
list(SORT installed)
if(NOT installed STREQUAL expected)
  message(FATAL_ERROR "installed headers: ${installed}\nexpected exactly: ${expected}")
endif()

# A probe that needs C++20, sees no bare trailswarm folder on its include path and links with
# nothing but what the package gives; built by CMake and by pkg-config below.
file(WRITE ${WORK_DIR}/probe/probe.cpp [=[
#include <trailswarm/trailswarm.hpp>
#if __has_include(<trailswarm.hpp>) || __has_include(<detector.hpp>)
#error "include/trailswarm itself is on the include path"
#endif
#include <iostream>
static_assert(__cplusplus >= 202002L, "the package gives its users C++20");
int main() {
  trailswarm::Detector detector{trailswarm::Config{}};
  std::cout << "trailswarm " << trailswarm::version() << "\n";  // as the installed tool says
  return detector.config().seed == 1 ? 0 : 1;
}
]=])
file(WRITE ${WORK_DIR}/probe/CMakeLists.txt [=[
cmake_minimum_required(VERSION 3.25)
project(probe LANGUAGES CXX)
find_package(trailswarm 0.1 REQUIRED)
add_executable(probe probe.cpp)
target_link_libraries(probe PRIVATE trailswarm::trailswarm)
]=])
run(${CMAKE_COMMAND} -S ${WORK_DIR}/probe -B ${WORK_DIR}/probe/build -G ${GENERATOR}
  -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH=${prefix})
run(${CMAKE_COMMAND} --build ${WORK_DIR}/probe/build)
run(${WORK_DIR}/probe/build/probe)
execute_process(COMMAND ${WORK_DIR}/probe/build/probe OUTPUT_VARIABLE probe_version)
execute_process(COMMAND ${prefix}/bin/trailswarm --version OUTPUT_VARIABLE tool_version)
if(NOT probe_version STREQUAL tool_version OR NOT probe_version MATCHES "^trailswarm [0-9]")
  message(FATAL_ERROR "trailswarm::version(): ${probe_version}, the tool: ${tool_version}")
endif()

# The examples, against the installed package only.
run(${CMAKE_COMMAND} -S ${EXAMPLE_DIR} -B ${WORK_DIR}/example -G ${GENERATOR}
  -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH=${prefix})
run(${CMAKE_COMMAND} --build ${WORK_DIR}/example)
run(${prefix}/bin/trailswarm demo --frames 10 --out ${WORK_DIR}/demo)
run(${WORK_DIR}/example/trail_overlay ${WORK_DIR}/demo/overlay.mp4 ${WORK_DIR}/example.mp4)
file(SIZE ${WORK_DIR}/example.mp4 size)
if(size LESS 1000)
  message(FATAL_ERROR "the example wrote an empty video (${size} bytes)")
endif()
execute_process(COMMAND ${WORK_DIR}/example/trail_stream ${WORK_DIR}/demo/overlay.mp4 2
  RESULT_VARIABLE code OUTPUT_VARIABLE out ERROR_VARIABLE out)
if(NOT code EQUAL 0 OR
   NOT out MATCHES "frame 9 \\(640x480\\): trail at [^\n]*\n10 frames, 0 dropped\n$")
  message(FATAL_ERROR "trail_stream (${code}) did not stream the 10 demo frames:\n${out}")
endif()

# pkg-config: exactly the library and what it links, then the probe compiled, linked and run.
find_program(PKG_CONFIG pkg-config REQUIRED)
set(ENV{PKG_CONFIG_PATH} ${prefix}/lib/pkgconfig)
execute_process(COMMAND ${PKG_CONFIG} --cflags --libs trailswarm OUTPUT_VARIABLE flags
  COMMAND_ERROR_IS_FATAL ANY)
separate_arguments(flags UNIX_COMMAND "${flags}")
set(libraries ${flags})
list(FILTER libraries INCLUDE REGEX "^-l")
list(SORT libraries)
set(expected -lhwy -lopencv_core -lopencv_imgcodecs -lopencv_imgproc -ltbb -ltrailswarm)
if(NOT libraries STREQUAL expected)
  message(FATAL_ERROR "trailswarm.pc links ${libraries}, expected exactly ${expected}")
endif()
run(${CXX} ${WORK_DIR}/probe/probe.cpp -o ${WORK_DIR}/probe/probe-pc ${flags})
run(${WORK_DIR}/probe/probe-pc)
if(PYTHON)
  run(${CMAKE_COMMAND} -E env PYTHONPATH=${prefix}/${PYTHON_DIR} ${PYTHON} -c
    "import trailswarm; assert trailswarm.__file__.startswith('${prefix}')")
endif()
message(STATUS "install_consumer: the public headers only; find_package and pkg-config "
  "consumers built and ran")
