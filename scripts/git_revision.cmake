# Writes OUTPUT, a header defining GRANUDIFF_GIT_REVISION as the short hash of SOURCE_DIR's HEAD
# ("unknown" outside a git checkout), only when its text changes: run at every build by the
# target granudiff_revision (CMakeLists.txt), so that the revision is the build's, not the
# configure's, and src/core/version.cpp recompiles only after a new commit.
#   cmake -DSOURCE_DIR=... -DOUTPUT=... -P scripts/git_revision.cmake
execute_process(COMMAND git rev-parse --short HEAD WORKING_DIRECTORY "${SOURCE_DIR}"
                OUTPUT_VARIABLE revision OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT revision)
  set(revision "unknown")
endif()
set(text "#define GRANUDIFF_GIT_REVISION \"${revision}\"\n")
set(old "")
if(EXISTS "${OUTPUT}")
  file(READ "${OUTPUT}" old)
endif()
if(NOT old STREQUAL text)
  file(WRITE "${OUTPUT}" "${text}")
endif()
