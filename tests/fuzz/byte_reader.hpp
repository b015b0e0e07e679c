#pragma once
// ByteReader: takes typed values off the front of a fuzz input. Once the input runs out every
// read returns zero bytes, so a target never reads past its data and a short input is still a
// complete (if dull) test case. The bit patterns are taken as they are: every NaN payload,
// denormal and infinity is reachable.
#include <cstddef>
#include <cstdint>
#include <cstring>

namespace qsmf::fuzz {

class ByteReader {
 public:
  ByteReader(const uint8_t* data, size_t size) : p_(data), n_(size) {}

  size_t remaining() const { return n_; }
  bool empty() const { return n_ == 0; }

  template <class T> T take() {
    T v{};
    unsigned char buf[sizeof(T)] = {};
    const size_t k = n_ < sizeof(T) ? n_ : sizeof(T);
    if (k != 0) std::memcpy(buf, p_, k);
    p_ += k;
    n_ -= k;
    std::memcpy(&v, buf, sizeof(T));
    return v;
  }

  uint8_t byte() { return take<uint8_t>(); }

  // The rest of the input, consumed.
  const uint8_t* rest(size_t& size) {
    const uint8_t* r = p_;
    size = n_;
    p_ += n_;
    n_ = 0;
    return r;
  }

 private:
  const uint8_t* p_;
  size_t n_;
};

}  // namespace qsmf::fuzz
