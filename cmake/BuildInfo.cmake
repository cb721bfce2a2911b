# Run at every build (cmake -P): writes build_info.hpp with the current git revision, touching
# the file only when its content changes, so a new commit is named without a re-configure.
execute_process(COMMAND git rev-parse --short HEAD WORKING_DIRECTORY "${SOURCE_DIR}"
                OUTPUT_VARIABLE TRIFUSE_GIT_REVISION OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT TRIFUSE_GIT_REVISION)
  set(TRIFUSE_GIT_REVISION "unknown")
endif()
execute_process(COMMAND git status --porcelain --untracked-files=no WORKING_DIRECTORY "${SOURCE_DIR}"
                OUTPUT_VARIABLE dirty OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(dirty)
  string(APPEND TRIFUSE_GIT_REVISION "-dirty")
endif()
configure_file("${SOURCE_DIR}/cmake/build_info.hpp.in" "${OUT}" @ONLY)
