# qsmf::warnings: the warning set every qsmf target builds with. INTERFACE so that linking it is
# all a target needs; -Werror only where asked (CI), so a newer compiler never breaks a user's build.
add_library(qsmf_warnings INTERFACE)
add_library(qsmf::warnings ALIAS qsmf_warnings)
target_compile_options(qsmf_warnings INTERFACE
  -Wall -Wextra -Wpedantic -Wconversion -Wsign-conversion -Wdouble-promotion -Wshadow
  $<$<BOOL:${QSMF_WERROR}>:-Werror>)
option(QSMF_SANITIZED "Set by the asan preset: the build runs under ASan/UBSan" OFF)
