#pragma once
// qsmf::hal::DbcSignal: one signal of a DBC message as plain data (what `SG_` and `SIG_VALTYPE_`
// say about its bits and scaling; names and units stay with the hosted parser, dbc.hpp), and
// the functions that take its raw value out of a frame's payload and put one in, and convert
// between raw and physical values. Freestanding (only <stdint.h>), allocation-free, constexpr;
// frames of up to 64 bytes (CAN FD) and signals of 1 to 64 bits.
//
// Bit numbering, as DBC files use it: bit b of the payload is bit (b % 8) of byte b / 8, bit 7
// being the byte's most significant.
//   Intel (@1, little-endian): start_bit is the signal's least significant bit; the signal
//     occupies bits start_bit .. start_bit + length - 1.
//   Motorola (@0, big-endian): start_bit is the signal's most significant bit; the following
//     bits run down to bit 0 of that byte, then on from bit 7 of the next byte. In "MSB0"
//     numbering (m = 8 * (b / 8) + 7 - b % 8, the payload read as one big-endian bit string)
//     the signal occupies m .. m + length - 1.
// Physical value = raw * factor + offset, where raw is the unsigned or two's-complement integer
// of the bits, or for SIG_VALTYPE_ 1/2 the IEEE single/double whose bit pattern they are.
#include <stdint.h>

namespace qsmf::hal {

enum class ByteOrder : uint8_t { motorola = 0, intel = 1 };                 // DBC @0 / @1
enum class SignalType : uint8_t { integer = 0, float32 = 1, float64 = 2 };  // SIG_VALTYPE_ 0/1/2
enum class MuxRole : uint8_t {
  none = 0,     // always present
  multiplexor,  // "M": its raw value selects the multiplexed signals
  multiplexed,  // "mN": present only when the multiplexor's raw value is mux_value
};

struct DbcSignal {
  uint16_t start_bit = 0;  // as the DBC writes it (see above), 0 .. 511
  uint8_t length = 1;      // bits, 1 .. 64 (32 for float32, 64 for float64)
  ByteOrder order = ByteOrder::intel;
  bool is_signed = false;  // '-' in the DBC (integer signals only)
  SignalType type = SignalType::integer;
  MuxRole mux = MuxRole::none;
  uint32_t mux_value = 0;  // for MuxRole::multiplexed
  double factor = 1.0;
  double offset = 0.0;
  // The physical range [min|max]. min == max == 0 is how DBC tools write "no range given": then
  // only NaN and infinities are out of range.
  double min = 0.0;
  double max = 0.0;
};

namespace dbc_detail {
// 2^n as a double for 0 <= n <= 64, exactly.
constexpr double pow2(unsigned n) {
  return n < 64 ? double(uint64_t(1) << n) : 18446744073709551616.0;
}
constexpr uint64_t low_mask(unsigned bits) {
  return bits >= 64 ? ~uint64_t(0) : (uint64_t(1) << bits) - 1u;
}
constexpr bool finite(double x) { return x == x && x - x == 0.0; }  // NaN and +-Inf fail
constexpr double fabs(double x) { return x < 0 ? -x : x; }
// round half away from zero of q, where -2^63 < q < 2^63 (the caller clamps first).
constexpr int64_t round_i64(double q) {
  if (q >= 4503599627370496.0 || q <= -4503599627370496.0)
    return int64_t(q);  // |q| >= 2^52: integral
  return q < 0 ? -int64_t(-q + 0.5) : int64_t(q + 0.5);
}
// the same for 0 <= q < 2^64.
constexpr uint64_t round_u64(double q) {
  if (q >= 4503599627370496.0) return uint64_t(q);
  return uint64_t(q + 0.5);
}
}  // namespace dbc_detail

// The signal's most significant bit in MSB0 numbering (Motorola) or its least significant bit in
// LSB0 numbering (Intel): where extract_raw starts.
constexpr unsigned first_bit(const DbcSignal& s) {
  if (s.order == ByteOrder::intel) return s.start_bit;
  return 8u * (s.start_bit / 8u) + 7u - s.start_bit % 8u;
}

// The signal is well formed: length 1..64, a float type with its own length, and its bits lie
// inside a payload of frame_len bytes (0 .. 64).
constexpr bool layout_fits(const DbcSignal& s, unsigned frame_len) {
  if (s.length < 1 || s.length > 64 || frame_len > 64) return false;
  if (s.type == SignalType::float32 && s.length != 32) return false;
  if (s.type == SignalType::float64 && s.length != 64) return false;
  return first_bit(s) + s.length <= 8u * frame_len;
}

// The signal's bits as an unsigned integer (not sign-extended). Precondition: layout_fits(s, n)
// for the payload's length n.
constexpr uint64_t extract_raw(const DbcSignal& s, const uint8_t* data) {
  uint64_t v = 0;
  unsigned got = 0;
  unsigned bit = first_bit(s);
  if (s.order == ByteOrder::intel) {
    while (got < s.length) {  // least significant part first
      const unsigned off = bit % 8u;
      const unsigned take = 8u - off < s.length - got ? 8u - off : s.length - got;
      const uint64_t part = (uint64_t(data[bit / 8u]) >> off) & dbc_detail::low_mask(take);
      v |= part << got;  // got < 64 here
      got += take;
      bit += take;
    }
  } else {
    while (got < s.length) {  // most significant part first; bit counts from each byte's MSB
      const unsigned off = bit % 8u;
      const unsigned avail = 8u - off;
      const unsigned take = avail < s.length - got ? avail : s.length - got;
      const uint64_t part =
          (uint64_t(data[bit / 8u]) >> (avail - take)) & dbc_detail::low_mask(take);
      v = (take >= 64 ? 0 : v << take) | part;
      got += take;
      bit += take;
    }
  }
  return v;
}

// Writes the low `length` bits of raw into the signal's bits, leaving every other bit alone.
// Precondition: layout_fits(s, n) for the payload's length n.
constexpr void insert_raw(const DbcSignal& s, uint64_t raw, uint8_t* data) {
  raw &= dbc_detail::low_mask(s.length);
  unsigned put = 0;
  unsigned bit = first_bit(s);
  if (s.order == ByteOrder::intel) {
    while (put < s.length) {
      const unsigned off = bit % 8u;
      const unsigned take = 8u - off < s.length - put ? 8u - off : s.length - put;
      const unsigned mask = unsigned(dbc_detail::low_mask(take)) << off;
      const unsigned part = unsigned((raw >> put) & dbc_detail::low_mask(take)) << off;
      uint8_t& b = data[bit / 8u];
      b = uint8_t((b & ~mask) | part);
      put += take;
      bit += take;
    }
  } else {
    while (put < s.length) {
      const unsigned off = bit % 8u;
      const unsigned avail = 8u - off;
      const unsigned take = avail < s.length - put ? avail : s.length - put;
      const unsigned shift_out = s.length - put - take;  // bits of raw below this part
      const unsigned sh = avail - take;                  // where the part sits in the byte
      const unsigned mask = unsigned(dbc_detail::low_mask(take)) << sh;
      const unsigned part = unsigned((raw >> shift_out) & dbc_detail::low_mask(take)) << sh;
      uint8_t& b = data[bit / 8u];
      b = uint8_t((b & ~mask) | part);
      put += take;
      bit += take;
    }
  }
}

// Two's complement of the low `length` bits (1..64).
constexpr int64_t sign_extend(uint64_t raw, unsigned length) {
  if (length >= 64) return int64_t(raw);  // C++20: modular conversion
  const uint64_t sign = uint64_t(1) << (length - 1);
  raw &= dbc_detail::low_mask(length);
  return (raw & sign) != 0 ? int64_t(raw | ~dbc_detail::low_mask(length)) : int64_t(raw);
}

// The raw value as a number before scaling: the integer (signed or not), or the IEEE value.
constexpr double raw_number(const DbcSignal& s, uint64_t raw) {
  switch (s.type) {
    case SignalType::float32: return double(__builtin_bit_cast(float, uint32_t(raw)));
    case SignalType::float64: return __builtin_bit_cast(double, raw);
    case SignalType::integer: break;
  }
  return s.is_signed ? double(sign_extend(raw, s.length)) : double(raw);
}

// raw * factor + offset, in double (the arithmetic DBC tools use; NaN or Inf for such IEEE
// raw values).
constexpr double to_physical(const DbcSignal& s, uint64_t raw) {
  return raw_number(s, raw) * s.factor + s.offset;
}

constexpr double decode_physical(const DbcSignal& s, const uint8_t* data) {
  return to_physical(s, extract_raw(s, data));
}

// The range check a decoded value must pass: finite, and within [min, max] when a range is
// given, with the slack of the signal's own resolution (half a raw step for integer signals, the
// rounding of a float or double of that size for IEEE signals), so that a bound written in
// decimal in the DBC does not refuse the raw value that is its nearest representation.
constexpr bool has_range(const DbcSignal& s) { return !(s.min == 0.0 && s.max == 0.0); }
constexpr bool in_range(const DbcSignal& s, double v) {
  if (!dbc_detail::finite(v)) return false;
  if (!has_range(s)) return true;
  const double big = dbc_detail::fabs(s.min) > dbc_detail::fabs(s.max) ? dbc_detail::fabs(s.min)
                                                                       : dbc_detail::fabs(s.max);
  double slack = 0;
  switch (s.type) {
    case SignalType::integer: slack = dbc_detail::fabs(s.factor) * 0.5; break;
    case SignalType::float32: slack = big * (1.0 / 8388608.0); break;           // 2^-23
    case SignalType::float64: slack = big * (1.0 / 4503599627370496.0); break;  // 2^-52
  }
  return v >= s.min - slack && v <= s.max + slack;
}

// What replaces a signal's DBC [min|max] in the range check, chosen once at setup. Real DBC
// files are often loose about ranges (a signed speed declared [0|127.5] refuses every negative
// reading), so the user may give the range (bounds) or turn it off. The override only rewrites
// min and max (with_range), so the per-frame check costs what it did.
struct DbcRange {
  enum class Kind : uint8_t {
    dbc = 0,  // the DBC's own [min|max]
    off,      // none: only NaN and infinities are refused
    bounds,   // [min, max] as given, met with the same resolution slack as a DBC range
  };
  Kind kind = Kind::dbc;
  double min = 0.0;
  double max = 0.0;
};

// bounds must be finite with min < max: [0|0] would read as "no range", and NaN would make
// every comparison false, so that nothing (or, reversed, everything) passed unnoticed.
constexpr bool valid_range(const DbcRange& r) {
  if (r.kind != DbcRange::Kind::bounds) return true;
  return dbc_detail::finite(r.min) && dbc_detail::finite(r.max) && r.min < r.max;
}

// The signal with its range replaced. off writes [0|0], the DBC's own "no range given", so that
// the check takes the path a range-less signal always took (infinite bounds would also pass
// every finite value, but make the slack infinite for IEEE signals and print as [-inf|inf]).
// Precondition: valid_range(r).
constexpr DbcSignal with_range(DbcSignal s, const DbcRange& r) {
  switch (r.kind) {
    case DbcRange::Kind::dbc: break;
    case DbcRange::Kind::off: s.min = s.max = 0.0; break;
    case DbcRange::Kind::bounds:
      s.min = r.min;
      s.max = r.max;
      break;
  }
  return s;
}

// The raw integer range of an integer signal, as doubles (2^64 - 1 reads as 2^64).
constexpr double raw_min(const DbcSignal& s) {
  return s.is_signed ? -dbc_detail::pow2(s.length - 1u) : 0.0;
}
constexpr double raw_max(const DbcSignal& s) {
  return s.is_signed ? dbc_detail::pow2(s.length - 1u) - 1.0 : dbc_detail::pow2(s.length) - 1.0;
}

// The raw bits for physical value v: round((v - offset) / factor) for integer signals, clamped to
// [min, max] (when a range is given) and to the raw range; the IEEE value (v - offset) / factor
// for float signals, clamped to the float range. saturated is set when v had to be clamped (or
// was NaN: raw 0). factor must not be 0 (the parser accepts 0 for decoding only; the node
// refuses such an output signal at setup).
constexpr uint64_t from_physical(const DbcSignal& s, double v, bool& saturated) {
  if (!(v == v)) {
    saturated = true;
    return 0;
  }
  if (has_range(s)) {
    if (v < s.min) {
      v = s.min;
      saturated = true;
    }
    if (v > s.max) {
      v = s.max;
      saturated = true;
    }
  }
  double q = (v - s.offset) / s.factor;
  if (!(q == q)) {  // inf - inf, 0 / 0
    saturated = true;
    return 0;
  }
  if (s.type == SignalType::float64) return __builtin_bit_cast(uint64_t, q);
  if (s.type == SignalType::float32) {
    constexpr double fmax = 3.4028234663852886e38;
    if (q > fmax) {
      q = fmax;
      saturated = true;
    }
    if (q < -fmax) {
      q = -fmax;
      saturated = true;
    }
    return __builtin_bit_cast(uint32_t, float(q));
  }
  const double lo = raw_min(s);
  // hi is exact up to 53 bits; above, it rounds up to 2^length (or 2^(length-1)), and q < hi
  // then means q is at most the largest double below it, which fits the raw range.
  const double hi = raw_max(s);
  if (q <= lo - 0.5) {
    if (q < lo - 0.5) saturated = true;
    return s.is_signed ? uint64_t(1) << (s.length - 1u) : 0u;  // the most negative raw value
  }
  if (!(q < hi + 0.5)) {
    saturated = true;
    return s.is_signed ? dbc_detail::low_mask(s.length - 1u) : dbc_detail::low_mask(s.length);
  }
  if (s.is_signed) return uint64_t(dbc_detail::round_i64(q)) & dbc_detail::low_mask(s.length);
  return q < 0 ? 0u : dbc_detail::round_u64(q);
}

constexpr void encode_physical(const DbcSignal& s, double v, uint8_t* data, bool& saturated) {
  insert_raw(s, from_physical(s, v, saturated), data);
}

}  // namespace qsmf::hal
