#pragma once
// Reading what a firmware run left behind (tests/boards/run_qemu.py puts it in one directory per
// core): report.txt (QSMF-... lines of key=value pairs), qsmf-out.bin and qsmf-counts.bin.
#include <stdint.h>

#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "fnv.hpp"

namespace qsmf::test {

using Fields = std::map<std::string, std::string>;

struct Report {
  // "QSMF-STEPS ultrasonic" -> fields; lines without a name= field are keyed by their tag alone.
  std::map<std::string, Fields> lines;

  const Fields& at(const std::string& key) const {
    const auto it = lines.find(key);
    if (it == lines.end())
      throw std::runtime_error("the firmware report has no line '" + key + "'");
    return it->second;
  }
  std::string get(const std::string& key, const std::string& field) const {
    const Fields& f = at(key);
    const auto it = f.find(field);
    if (it == f.end()) throw std::runtime_error("report line '" + key + "' has no " + field + "=");
    return it->second;
  }
  uint64_t num(const std::string& key, const std::string& field) const {
    return std::stoull(get(key, field), nullptr, 0);
  }
};

inline Report read_report(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path + " (did the qemu run fixture run?)");
  Report r;
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream ss(line);
    std::string tag;
    ss >> tag;
    if (tag.rfind("QSMF-", 0) != 0) continue;
    Fields f;
    std::string kv;
    while (ss >> kv) {
      const auto eq = kv.find('=');
      if (eq != std::string::npos) f[kv.substr(0, eq)] = kv.substr(eq + 1);
    }
    const auto name = f.find("name");
    r.lines[name == f.end() ? tag : tag + " " + name->second] = f;
  }
  return r;
}

template <class Word> std::vector<Word> read_words(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + path);
  std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (bytes.size() % sizeof(Word) != 0) throw std::runtime_error(path + ": truncated");
  std::vector<Word> w(bytes.size() / sizeof(Word));
  for (size_t i = 0; i < w.size(); ++i) {
    Word v = 0;
    for (size_t b = 0; b < sizeof(Word); ++b)  // the targets are little-endian
      v = Word(v | Word(Word(static_cast<unsigned char>(bytes[i * sizeof(Word) + b])) << (8 * b)));
    w[i] = v;
  }
  return w;
}

// The command's standard output (for nm, objdump, size on the firmware images).
inline std::string capture(const std::string& cmd) {
  std::string out;
  FILE* p = popen(cmd.c_str(), "r");
  if (p == nullptr) throw std::runtime_error("cannot run: " + cmd);
  char buf[4096];
  size_t n;
  while ((n = fread(buf, 1, sizeof buf, p)) > 0) out.append(buf, n);
  if (pclose(p) != 0) throw std::runtime_error("command failed: " + cmd);
  return out;
}

// An image's sections (`size -A`): .text counts the code's unwind and init tables too.
struct Sizes {
  uint64_t text = 0, data = 0, bss = 0, stack = 0;
};
inline Sizes image_sizes(const std::string& size_tool, const std::string& elf) {
  std::istringstream in(capture(size_tool + " -A " + elf));
  Sizes s;
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream row(line);
    std::string sec;
    uint64_t n = 0;
    if (!(row >> sec >> n)) continue;
    if (sec == ".text" || sec == ".ARM.exidx" || sec == ".init_array") s.text += n;
    if (sec == ".data") s.data += n;
    if (sec == ".bss") s.bss += n;
    if (sec == ".stack") s.stack += n;
  }
  return s;
}

using Fnv = qsmf::board::Fnv;  // the firmware's checksum (boards/common/fnv.hpp), recomputed here

}  // namespace qsmf::test
