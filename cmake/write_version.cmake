# Writes the version header at build time (not only at configure time), so a result file always
# names the commit the binary was built from; "+dirty" marks uncommitted changes. The header is
# rewritten only when its text changes, so an unchanged commit rebuilds nothing.
execute_process(COMMAND git rev-parse --short=12 HEAD WORKING_DIRECTORY ${SOURCE_DIR}
                OUTPUT_VARIABLE ATLAS_GIT_COMMIT OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT ATLAS_GIT_COMMIT)
  set(ATLAS_GIT_COMMIT "unknown")
else()
  execute_process(COMMAND git status --porcelain --untracked-files=no WORKING_DIRECTORY ${SOURCE_DIR}
                  OUTPUT_VARIABLE ATLAS_GIT_STATUS OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  if(ATLAS_GIT_STATUS)
    string(APPEND ATLAS_GIT_COMMIT "+dirty")
  endif()
endif()
configure_file(${SOURCE_DIR}/harness/run/version.h.in ${OUTPUT}.new @ONLY)
file(READ ${OUTPUT}.new new_text)
if(EXISTS ${OUTPUT})
  file(READ ${OUTPUT} old_text)
else()
  set(old_text "")
endif()
if(NOT new_text STREQUAL old_text)
  file(RENAME ${OUTPUT}.new ${OUTPUT})
else()
  file(REMOVE ${OUTPUT}.new)
endif()
