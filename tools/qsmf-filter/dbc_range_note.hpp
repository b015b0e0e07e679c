#pragma once
// What qsmf-filter, qsmf-tune and the playground say where a DBC's own range refused readings:
// loose ranges in real files are common, and the refusal otherwise looks like a sensor fault.
#include <string>

#include "qsmf/hal/host/dbc.hpp"
#include "qsmf/hal/host/dbc_log.hpp"

namespace qsmf::cli {

inline constexpr const char* dbc_range_advice =
    " (if that range is wrong: --range LO:HI or --range off)";

// The line about the values the DBC's own range refused (empty where none was, or the range was
// not the DBC's).
std::string dbc_range_note(const hal::DbcLogCounts& counts, const std::string& signal,
                           hal::DbcRange::Kind kind);

}  // namespace qsmf::cli
