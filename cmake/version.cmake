# Writes OUT (a header) with the checkout's commit, at every build, so `caustic --version` names
# the commit the binary was built from (not the one CMake was configured at).
execute_process(COMMAND git rev-parse --short HEAD WORKING_DIRECTORY "${ROOT}"
                OUTPUT_VARIABLE commit OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
execute_process(COMMAND git status --porcelain --untracked-files=no WORKING_DIRECTORY "${ROOT}"
                OUTPUT_VARIABLE dirty OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT commit)
  set(commit "unknown")
elseif(dirty)
  set(commit "${commit}+changes")
endif()
file(WRITE "${OUT}.tmp" "#pragma once\n#define CAUSTIC_COMMIT \"${commit}\"\n")
file(COPY_FILE "${OUT}.tmp" "${OUT}" ONLY_IF_DIFFERENT)
