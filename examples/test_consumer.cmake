# ctest install_consumer: installs the build tree into a scratch prefix, then builds and runs
# examples/ against it with find_package(trailswarm), and links a probe through pkg-config.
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
foreach(file include/trailswarm/trailswarm.hpp include/trailswarm/pipeline/detector.hpp
    include/trailswarm/core/config.hpp include/trailswarm/kernels/map_kernels.hpp bin/trailswarm
    lib/cmake/trailswarm/trailswarmConfig.cmake lib/cmake/trailswarm/FindOpenCVModules.cmake
    lib/pkgconfig/trailswarm.pc)
  if(NOT EXISTS ${prefix}/${file})
    message(FATAL_ERROR "not installed: ${file}")
  endif()
endforeach()

# The example, against the installed package only.
run(${CMAKE_COMMAND} -S ${EXAMPLE_DIR} -B ${WORK_DIR}/example -G ${GENERATOR}
  -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH=${prefix})
run(${CMAKE_COMMAND} --build ${WORK_DIR}/example)
run(${prefix}/bin/trailswarm demo --frames 10 --out ${WORK_DIR}/demo)
run(${WORK_DIR}/example/trail_overlay ${WORK_DIR}/demo/overlay.mp4 ${WORK_DIR}/example.mp4)
file(SIZE ${WORK_DIR}/example.mp4 size)
if(size LESS 1000)
  message(FATAL_ERROR "the example wrote an empty video (${size} bytes)")
endif()

# pkg-config: compile, link and run a probe.
find_program(PKG_CONFIG pkg-config REQUIRED)
set(ENV{PKG_CONFIG_PATH} ${prefix}/lib/pkgconfig)
execute_process(COMMAND ${PKG_CONFIG} --cflags --libs trailswarm OUTPUT_VARIABLE flags
  COMMAND_ERROR_IS_FATAL ANY)
separate_arguments(flags UNIX_COMMAND "${flags}")
file(WRITE ${WORK_DIR}/probe.cpp "#include <trailswarm/pipeline/detector.hpp>\nint main() {\n"
  "  trailswarm::Detector d{trailswarm::Config{}};\n  return d.config().seed == 1 ? 0 : 1;\n}\n")
run(${CXX} ${WORK_DIR}/probe.cpp -o ${WORK_DIR}/probe ${flags})
run(${WORK_DIR}/probe)
if(PYTHON)
  run(${CMAKE_COMMAND} -E env PYTHONPATH=${prefix}/${PYTHON_DIR} ${PYTHON} -c
    "import trailswarm; assert trailswarm.__file__.startswith('${prefix}')")
endif()
message(STATUS "install_consumer: find_package and pkg-config consumers built and ran")
