# ctest version: `trailswarm --version` and `trailswarm version` print the release of
# CMakeLists.txt and, in a git checkout, the commit checked out (asked of git here, not taken from
# the build); trailswarm_version() (cmake/version.cmake) gives the release alone where there is no
# commit of the tree's own to take: no git, or no .git (a tarball, also one unpacked inside
# another repository).
# Arguments: CLI, SOURCE_DIR, RELEASE, GIT (may be empty), WORK_DIR.
cmake_minimum_required(VERSION 3.25)
include(${SOURCE_DIR}/cmake/version.cmake)

function(expect what actual wanted)
  if(NOT actual STREQUAL wanted)
    message(FATAL_ERROR "${what}: '${actual}', expected '${wanted}'")
  endif()
endfunction()

set(expected ${RELEASE})
if(GIT AND EXISTS ${SOURCE_DIR}/.git)
  execute_process(COMMAND ${GIT} -C ${SOURCE_DIR} rev-parse HEAD RESULT_VARIABLE code
    OUTPUT_VARIABLE commit ERROR_QUIET OUTPUT_STRIP_TRAILING_WHITESPACE)
  if(code EQUAL 0)
    string(SUBSTRING ${commit} 0 12 commit)
    set(expected "${RELEASE}+g${commit}")
  endif()
endif()
foreach(ask --version version)
  execute_process(COMMAND ${CLI} ${ask} RESULT_VARIABLE code OUTPUT_VARIABLE out)
  expect("trailswarm ${ask} (exit ${code})" "${out}" "trailswarm ${expected}\n")
endforeach()

trailswarm_version(version ${RELEASE} ${SOURCE_DIR} "${GIT}")
expect("trailswarm_version() of the source tree" "${version}" "${expected}")
if(NOT expected STREQUAL RELEASE AND NOT version_DEPENDS)
  message(FATAL_ERROR "no git file to configure again on when the commit changes")
endif()
trailswarm_version(version ${RELEASE} ${SOURCE_DIR} "")
expect("trailswarm_version() without git" "${version}" "${RELEASE}")
file(REMOVE_RECURSE ${WORK_DIR})
file(MAKE_DIRECTORY ${WORK_DIR}/unpacked)  # inside the build tree, maybe inside a checkout
trailswarm_version(version ${RELEASE} ${WORK_DIR}/unpacked "${GIT}")
expect("trailswarm_version() of a tree without .git" "${version}" "${RELEASE}")
message(STATUS "version: trailswarm ${expected}")
