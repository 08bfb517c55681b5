# Writes OUT from IN with the source tree's `git describe` as
# WHIPPLE_GIT_VERSION. Run at every build (the whipple_git_version target):
# configure_file rewrites OUT only when the version changed, so a build after
# a new commit or a first edit recompiles that one file and nothing else.
execute_process(COMMAND git describe --always --dirty --tags
                WORKING_DIRECTORY ${SOURCE_DIR}
                OUTPUT_VARIABLE WHIPPLE_GIT_VERSION OUTPUT_STRIP_TRAILING_WHITESPACE
                ERROR_QUIET)
if(NOT WHIPPLE_GIT_VERSION)
  set(WHIPPLE_GIT_VERSION "unknown")
endif()
configure_file(${IN} ${OUT} @ONLY)
