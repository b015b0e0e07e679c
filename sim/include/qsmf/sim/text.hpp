#pragma once
// Small text helpers for the scenario and budget files and the CSV reader.
#include <string>
#include <vector>

namespace qsmf::sim {

std::string trim(const std::string& s);
// Splits at any of the separator characters; keeps empty fields.
std::vector<std::string> split(const std::string& s, const char* seps);
// Whitespace-separated words.
std::vector<std::string> words(const std::string& s);
// Whole-string number; throws std::invalid_argument("<where>: '<text>' is not a number").
double parse_double(const std::string& text, const std::string& where);
long long parse_int(const std::string& text, const std::string& where);
// Formats a double with %.*g (for tables and CSVs; 17 digits gives round-trip output).
std::string fmt(double x, int digits = 6);

}  // namespace qsmf::sim
