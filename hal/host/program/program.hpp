#pragma once
// What every qsmf program says the same way, so that a user meets one convention (GNU's) in all
// of them: --version, and the usage errors that are the same mistake in every tool. Each
// program prints these as "<program>: <message>" on standard error and exits 2.
// Host only, and not installed: a user's program has its own version; qsmf's own number is the
// core's qsmf/version.hpp.
#include <string>
#include <string_view>

namespace qsmf::program {

// `git describe --always --dirty` of the source tree the program was built from (e.g.
// "840a3d9" or "840a3d9-dirty"), taken at build time; "" when it was not built from a git
// checkout (a release tarball, a tree inside another project's repository).
const char* git_revision();

// --version's text: "<program> (qsmf) <version>\n", then "git <revision>\n" when there is one.
std::string version_text(std::string_view program);

// The same on one line, for a log or a status: "qsmf <version>" or "qsmf <version> (git <rev>)".
std::string version_summary();

// --version: writes version_text(program) to standard output; returns the exit status (1 when
// standard output could not be written, e.g. a full disk), as --help does.
int print_version(std::string_view program);

// "unknown option 'OPTION' (see --help)", OPTION escaped as every message quotes untrusted text.
std::string unknown_option(std::string_view option);

// "OPTION needs a value (see --help)": the option came last, without its value.
std::string missing_value(std::string_view option);

}  // namespace qsmf::program
