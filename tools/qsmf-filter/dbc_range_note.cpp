#include "dbc_range_note.hpp"

namespace qsmf::cli {

std::string dbc_range_note(const hal::DbcLogCounts& counts, const std::string& signal,
                           hal::DbcRange::Kind kind) {
  if (counts.refused_range == 0 || kind != hal::DbcRange::Kind::dbc) return {};
  return std::to_string(counts.refused_range) + " values of " + signal + " outside the DBC's " +
         hal::range_text(counts.checked) + " refused" + dbc_range_advice;
}

}  // namespace qsmf::cli
