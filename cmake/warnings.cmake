# qsmf::warnings: the warning set every qsmf target builds with. INTERFACE so that linking it is
# all a target needs; -Werror only where asked (CI), so a newer compiler never breaks a user's build.
add_library(qsmf_warnings INTERFACE)
add_library(qsmf::warnings ALIAS qsmf_warnings)
target_compile_options(qsmf_warnings INTERFACE
  -Wall -Wextra -Wpedantic -Wconversion -Wsign-conversion -Wdouble-promotion -Wshadow
  $<BUILD_INTERFACE:$<$<BOOL:${QSMF_WERROR}>:-Werror>>)
# Installed with the package (the static host libraries name it in their link interface); an
# installed qsmf::warnings never carries -Werror.
qsmf_install_library(qsmf_warnings)
option(QSMF_SANITIZED "Set by the asan preset: the build runs under ASan/UBSan" OFF)
