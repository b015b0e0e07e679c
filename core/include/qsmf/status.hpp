#pragma once
// Status: what setup returns. Only setup can fail; the per-sample step never fails, it degrades
// safely (a rejected sample is counted and the output holds), as CMSIS-DSP's arm_status does.
//
// The setup contract, the same for every filter and comparator, float and fixed point (Filter,
// FixedFilter, Bank, EsdsEuler, EsdsRk4, Butterworth, Median, OneEuro, KalmanCV, VelocityStage):
//   X::params_type                          the parameters, in physical units (s, Hz, units/s^2)
//   static constexpr Status X::check(p)     the one check of them; constexpr, so that a firmware
//                                           can static_assert(X::check(p) == qsmf::Status::ok)
//   constexpr explicit X(const params_type&) runs check() and never misbehaves, whatever p holds
//   constexpr Status X::status() const      what check() said at construction
// A refused filter (status() != ok) is inert: its output and derivative are 0 and stay 0
// whatever it is fed, and reset() leaves it there. It counts in rejected() only the samples
// every filter of its kind refuses (NaN, +-Inf, out of range), and saturates nothing. Nothing
// is computed from the refused parameters, so no NaN or Inf parameter reaches the state. The
// refusal costs the step nothing where the coefficients can carry it (zero gains hold the state at rest: Filter,
// FixedFilter, Bank, the ESDS integrators, 1 euro, fixed-point Butterworth); where the input
// reaches the output directly it is a sample bound that every sample fails (float
// Butterworth: the bound is loaded either way) or one compare per sample (Median, whose window
// passes samples through). The host's front ends never run one: sim/registry refuses the
// parameters first, with to_string(status) and the parameter's name.
#include <stdint.h>

namespace qsmf {

enum class Status : uint8_t {
  ok = 0,
  bad_F,             // F <= 0 or not finite
  bad_alpha,         // alpha < 1 or not finite
  bad_T,             // T <= 0 or not finite
  bad_range,         // F*T*T underflows to 0, (alpha+1)*F*T*T exceeds max/4, or 1/T is not finite
  fixed_overflow,    // fixed point: alpha*c or 1/T does not fit the internal format
  fixed_resolution,  // fixed point: c = F*T^2 rounds to fewer than 16 LSBs; add guard bits
  bad_cutoff,        // comparators: a cutoff frequency <= 0, not finite, or at/above Nyquist (1/2T)
  bad_window,        // median: window N even, 0, or above the capacity template parameter
  bad_param,         // comparators: another parameter out of its domain (e.g. 1-euro beta < 0)
  unstable_coeffs,  // Butterworth: cutoff*T so small that the rounded coefficients are unstable or off
  bad_lane,         // Bank::set: lane index i >= N
};

constexpr const char* to_string(Status s) {
  switch (s) {
    case Status::ok: return "ok";
    case Status::bad_F: return "F must be finite and > 0";
    case Status::bad_alpha: return "alpha must be finite and >= 1";
    case Status::bad_T: return "T must be finite and > 0";
    case Status::bad_range:
      return "F*T^2 underflows to 0, (alpha+1)*F*T^2 exceeds a quarter of the largest number, or "
             "1/T is not finite";
    case Status::fixed_overflow: return "alpha*F*T^2 or 1/T does not fit the fixed-point format";
    case Status::fixed_resolution:
      return "F*T^2 is below 16 LSB of the fixed-point format: use more guard bits";
    case Status::bad_cutoff:
      return "cutoff must be finite, > 0 and below the Nyquist frequency 1/(2T)";
    case Status::bad_window: return "median window must be odd, >= 1 and at most the capacity";
    case Status::bad_param: return "a comparator parameter is out of its domain";
    case Status::unstable_coeffs:
      return "cutoff*T is too small for this number type: the rounded biquad coefficients would be "
             "unstable or move the cutoff (use double or fixed point)";
    case Status::bad_lane: return "lane index beyond the bank's N lanes";
  }
  return "unknown status";
}

}  // namespace qsmf
