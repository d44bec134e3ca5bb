# The version string of trailswarm: project(VERSION) of CMakeLists.txt, and "+g" and the first 12
# hex digits of the git commit when the source tree is a git checkout ("0.1.0+g1a2b3c4d5e6f"; the
# SemVer and PEP 440 form of build metadata). A source tree without its own .git (a tarball, a
# `git archive`, a Debian source package) or a machine without git gives the release alone.
#
# trailswarm_version(<out> <release> <source dir> <git executable or "">): sets <out> in the
# caller's scope, and <out>_DEPENDS to the git files whose change means another commit (HEAD, the
# branch's ref, packed-refs), for CMAKE_CONFIGURE_DEPENDS.
function(trailswarm_version out release source_dir git)
  set(version ${release})
  set(depends "")
  # Only the tree's own repository: an unpacked tarball inside someone's home-directory
  # repository must not take that repository's commit.
  if(git AND EXISTS ${source_dir}/.git)
    execute_process(COMMAND ${git} -C ${source_dir} rev-parse --verify --short=12 HEAD
      RESULT_VARIABLE code OUTPUT_VARIABLE commit ERROR_QUIET OUTPUT_STRIP_TRAILING_WHITESPACE)
    if(code EQUAL 0 AND commit MATCHES "^[0-9a-f]+$")
      set(version "${release}+g${commit}")
      execute_process(COMMAND ${git} -C ${source_dir} symbolic-ref -q HEAD
        OUTPUT_VARIABLE ref ERROR_QUIET OUTPUT_STRIP_TRAILING_WHITESPACE)
      foreach(path HEAD ${ref} packed-refs)
        execute_process(COMMAND ${git} -C ${source_dir} rev-parse --path-format=absolute
          --git-path ${path} OUTPUT_VARIABLE file ERROR_QUIET OUTPUT_STRIP_TRAILING_WHITESPACE)
        if(EXISTS "${file}")
          list(APPEND depends ${file})
        endif()
      endforeach()
    endif()
  endif()
  set(${out} ${version} PARENT_SCOPE)
  set(${out}_DEPENDS ${depends} PARENT_SCOPE)
endfunction()
