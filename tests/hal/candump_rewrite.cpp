// candump_rewrite IN OUT: reads a candump log with qsmf's LogReader and writes every frame back
// with LogWriter. Used by python_can_roundtrip.py to round-trip against python-can's reader and
// writer. Exit 0 on success; 2 with "IN: line N, column C: reason" on the first bad line.
#include <cstdio>
#include <fstream>
#include <iostream>

#include "qsmf/hal/host/candump_log.hpp"

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: candump_rewrite IN.log OUT.log\n");
    return 1;
  }
  std::ifstream in(argv[1]);
  if (!in) {
    std::fprintf(stderr, "%s: cannot open\n", argv[1]);
    return 1;
  }
  std::ofstream out(argv[2]);
  qsmf::hal::LogReader reader(in);
  qsmf::hal::LogWriter writer(out);
  qsmf::hal::LogRecord rec;
  long n = 0;
  while (reader.next(rec)) {
    if (!writer.write(rec)) {
      std::fprintf(stderr, "%s: frame %ld cannot be written\n", argv[2], n + 1);
      return 1;
    }
    ++n;
  }
  if (!reader.error().ok()) {
    std::fprintf(stderr, "%s: %s\n", argv[1], reader.describe_error().c_str());
    return 2;
  }
  std::printf("%ld frames\n", n);
  return 0;
}
