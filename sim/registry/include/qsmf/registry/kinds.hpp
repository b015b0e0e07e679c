#pragma once
// The filters every host front end offers and the number types they run in. One name each:
// qsmf-filter spells them as given here (--filter esds-be, --type q16_16); Python uses
// identifier() (esds_be) and dtype() (float64) for the same entries.
#include <stddef.h>
#include <stdint.h>

#include <array>
#include <optional>
#include <string>
#include <string_view>

namespace qsmf::registry {

enum class Kind : uint8_t {
  qsmf,
  esds_be,
  esds_euler,
  esds_rk4,
  butterworth,
  median,
  one_euro,
  kalman,
  velocity_stage,
  gated_stage,  // qsmf::GatedStage: the Kalman filter on the samples within a gate of qsmf's x1
  auto_         // qsmf::AutoFilter: qsmf that chooses its own F while it runs ("auto")
};
enum class NumberType : uint8_t { f64, f32, q16_16, q8_24, q24_8, q1_15 };

inline constexpr std::array<Kind, 11> all_kinds{
    Kind::qsmf,           Kind::esds_be,     Kind::esds_euler, Kind::esds_rk4,
    Kind::butterworth,    Kind::median,      Kind::one_euro,   Kind::kalman,
    Kind::velocity_stage, Kind::gated_stage, Kind::auto_};
inline constexpr std::array<NumberType, 6> all_types{NumberType::f64,    NumberType::f32,
                                                     NumberType::q16_16, NumberType::q8_24,
                                                     NumberType::q24_8,  NumberType::q1_15};

const char* name(Kind k);        // "qsmf", "esds-be", "esds-euler", ..., "kalman", "velocity-stage"
std::string identifier(Kind k);  // the name as an identifier: "esds_be", "one_euro"
const char* name(NumberType t);  // "double", "float", "q16_16", ...
const char* dtype(NumberType t);  // numpy's name: "float64", "float32", "q16_16", ...
std::optional<NumberType> type_named(std::string_view name_or_dtype);

constexpr bool is_fixed(NumberType t) { return t != NumberType::f64 && t != NumberType::f32; }
// The fraction bits of a fixed-point type (0 for the float types).
int frac_bits(NumberType t);
// Whether the core has the kind in the number type: the comparators without a fixed-point
// version (ESDS-Euler, ESDS-RK4, 1€, the CV Kalman, the velocity and gated stages) are float
// only, and so is auto while qsmf::AutoFilter is (float and double).
bool has_version(Kind k, NumberType t);

// The shortest text that reads back as x (std::to_chars: 200, 0.001, 1e+05, nan), for messages.
std::string shortest(double x);

// The largest median window offered (the window lives inside the filter object).
inline constexpr uint32_t median_capacity = 4095;

// Kind auto's candidates: qsmf::AutoFilter<R, auto_candidates>. Eight, the firmware
// target on the M4F, so that a host front end computes what that firmware computes; with the
// ladder's default step 4 they span 4^7, about four decades around the live F, so a start far
// off is corrected in a switch or two.
inline constexpr size_t auto_candidates = 8;

}  // namespace qsmf::registry
