# Regenerates the version header at build time (so the git version recorded
# in outputs follows commits), rewriting it only when it changes.
execute_process(COMMAND git describe --always --dirty --tags
                WORKING_DIRECTORY ${SRC}
                OUTPUT_VARIABLE SANDFISH_GIT_VERSION
                OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT SANDFISH_GIT_VERSION)
  set(SANDFISH_GIT_VERSION "unknown")
endif()
configure_file(${SRC}/src/sandfish/version.hpp.in ${OUT}.tmp @ONLY)
file(COPY_FILE ${OUT}.tmp ${OUT} ONLY_IF_DIFFERENT)
