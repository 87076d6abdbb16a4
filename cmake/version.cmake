# Writes the generated src/version.h (from src/version.h.in): the version and the git commit
# of the source tree as it is *now*, "-dirty" if tracked files differ from it. Run at
# configure time and again at every build (the cablefit_version target), so that outputs
# never record the commit of an older configure; configure_file rewrites the header only
# when its text changes, so an unchanged commit recompiles nothing.
# Inputs: VERSION_IN, VERSION_OUT, SOURCE_DIR, PROJECT_VERSION, PROJECT_SOURCE_DIR.
execute_process(COMMAND git rev-parse --short=12 HEAD
  WORKING_DIRECTORY ${SOURCE_DIR} OUTPUT_VARIABLE CABLEFIT_GIT_COMMIT
  OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
execute_process(COMMAND git status --porcelain --untracked-files=no
  WORKING_DIRECTORY ${SOURCE_DIR} OUTPUT_VARIABLE CABLEFIT_GIT_DIRTY
  OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT CABLEFIT_GIT_COMMIT)
  set(CABLEFIT_GIT_COMMIT "unknown")
elseif(CABLEFIT_GIT_DIRTY)
  set(CABLEFIT_GIT_COMMIT "${CABLEFIT_GIT_COMMIT}-dirty")
endif()
configure_file(${VERSION_IN} ${VERSION_OUT} @ONLY)
