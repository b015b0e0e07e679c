#pragma once
// Line: a fixed-size text line for the firmware's report (no printf, no heap). Numbers are
// printed as decimal or as raw hex bits, which the host test decodes exactly.
#include <stdint.h>

#include "semihosting.hpp"

namespace qsmf::board {

class Line {
 public:
  Line() {}  // user-provided: Line{} leaves the buffer unfilled (no memset call)
  Line& str(const char* s) {
    while (*s != 0) put(*s++);
    return *this;
  }
  // 32 and 64 bits apart, so that an image printing only 32-bit numbers links no 64-bit
  // division helper (its size is then the filter's and the board's, not the formatter's).
  Line& dec(uint32_t v) {
    char tmp[10];
    int n = 0;
    do {
      tmp[n++] = char('0' + v % 10u);
      v /= 10u;
    } while (v != 0);
    while (n > 0) put(tmp[--n]);
    return *this;
  }
  Line& dec64(uint64_t v) {
    if (v <= 0xFFFFFFFFu) return dec(uint32_t(v));
    char tmp[20];
    int n = 0;
    do {
      tmp[n++] = char('0' + v % 10u);
      v /= 10u;
    } while (v != 0);
    while (n > 0) put(tmp[--n]);
    return *this;
  }
  Line& hex(uint32_t v) {
    str("0x");
    for (int i = 7; i >= 0; --i) put("0123456789abcdef"[(v >> (4 * i)) & 0xFu]);
    return *this;
  }
  Line& kv(const char* key, uint32_t v) { return str(" ").str(key).str("=").dec(v); }
  Line& kv64(const char* key, uint64_t v) { return str(" ").str(key).str("=").dec64(v); }
  Line& kx(const char* key, uint32_t v) { return str(" ").str(key).str("=").hex(v); }
  Line& ks(const char* key, const char* v) { return str(" ").str(key).str("=").str(v); }
  // value / 100 with two decimals: means are reported in hundredths of an instruction.
  Line& centi(const char* key, uint64_t v100) {
    str(" ").str(key).str("=").dec64(v100 / 100u).str(".");
    const uint32_t f = uint32_t(v100 % 100u);
    put(char('0' + f / 10u));
    put(char('0' + f % 10u));
    return *this;
  }
  void emit() {
    buf_[n_ < sizeof(buf_) - 2 ? n_ : sizeof(buf_) - 2] = '\n';
    buf_[(n_ < sizeof(buf_) - 2 ? n_ : sizeof(buf_) - 2) + 1] = 0;
    semihosting::write0(buf_);
    n_ = 0;
  }

 private:
  void put(char c) {
    if (n_ < sizeof(buf_) - 2) buf_[n_++] = c;
  }
  char buf_[200];
  unsigned n_ = 0;
};

}  // namespace qsmf::board
