#include "data_dir.hpp"

#include <unistd.h>

#include <filesystem>
#include <system_error>

namespace qsmf::sim {

std::string default_data_dir() {
  char self[4096];
  const ssize_t n = readlink("/proc/self/exe", self, sizeof self - 1);
  if (n > 0) {
    self[n] = 0;
    const std::filesystem::path installed =
        (std::filesystem::path(self).parent_path() / QSMF_SIM_INSTALLED_DATA).lexically_normal();
    std::error_code ec;
    if (std::filesystem::is_directory(installed / "scenarios", ec)) return installed.string();
  }
  return QSMF_SIM_DATA_DIR;
}

}  // namespace qsmf::sim
