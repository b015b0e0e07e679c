#include "program.hpp"

#include <cstdio>

#include "git_revision.hpp"  // generated at build time by cmake/git_revision.cmake
#include "qsmf/hal/host/text_escape.hpp"
#include "qsmf/version.hpp"

namespace qsmf::program {

const char* git_revision() { return QSMF_GIT_REVISION; }

std::string version_text(std::string_view program) {
  std::string s(program);
  s += " (qsmf) ";
  s += version_string;
  s += '\n';
  if (*git_revision() != '\0') {
    s += "git ";
    s += git_revision();
    s += '\n';
  }
  return s;
}

std::string version_summary() {
  std::string s = "qsmf ";
  s += version_string;
  if (*git_revision() != '\0') {
    s += " (git ";
    s += git_revision();
    s += ')';
  }
  return s;
}

int print_version(std::string_view program) {
  const std::string text = version_text(program);
  const bool written = std::fwrite(text.data(), 1, text.size(), stdout) == text.size();
  return written && std::fflush(stdout) == 0 ? 0 : 1;
}

std::string unknown_option(std::string_view option) {
  return "unknown option '" + hal::escape_text(option) + "' (see --help)";
}

std::string missing_value(std::string_view option) {
  return hal::escape_text(option) + " needs a value (see --help)";
}

}  // namespace qsmf::program
