#pragma once
// Where qsmf-sim finds its data (scenarios/, budgets.txt) when not told.
#include <string>

namespace qsmf::sim {

// An installed program (a cmake --install, the Debian package, an extracted copy anywhere) has
// its data at QSMF_SIM_INSTALLED_DATA relative to its own directory (bin/../share/qsmf/sim); a
// program in its build tree has none there and uses the source tree it was built from.
std::string default_data_dir();

}  // namespace qsmf::sim
