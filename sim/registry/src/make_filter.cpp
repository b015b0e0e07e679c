// Spec -> core filter: the parameters in the filter's own number type, the core's check()
// for each, and the Box that runs it. The only place that knows which core type is which kind.
#include "qsmf/registry/make_filter.hpp"

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <type_traits>

#include "qsmf/comparators.hpp"
#include "qsmf/gated_stage.hpp"
#include "qsmf/qsmf.hpp"
#include "qsmf/registry/box.hpp"

namespace qsmf::registry {
namespace {

using qsmf::Status;

// Parameter i in the filter's float type R, rounded once: from the text where there is one.
template <class R> R at(const Spec& s, size_t i) {
  if constexpr (std::is_same_v<R, float>) {
    if (i < s.texts.size() && !s.texts[i].empty()) return std::strtof(s.texts[i].c_str(), nullptr);
  }
  return R(s.values[i]);
}

template <class R> qsmf::Params<R> sliding(const Spec& s) {
  const bool alpha_is_one = s.kind != Kind::qsmf;  // esds-be is (21) with alpha = 1; (1) has none
  return alpha_is_one ? qsmf::Params<R>{at<R>(s, 0), R(1), at<R>(s, 1)}
                      : qsmf::Params<R>{at<R>(s, 0), at<R>(s, 1), at<R>(s, 2)};
}

template <class S> using MedianOf = qsmf::Median<S, median_capacity>;

qsmf::MedianParams median_params(const Spec& s) {
  const double n = s.values[0];  // a window beyond what is offered is no window: bad_window
  return qsmf::MedianParams{n >= 1 && n <= double(median_capacity) ? uint32_t(n) : 0u, s.values[1]};
}

template <class R> qsmf::OneEuroParams<R> one_euro_params(const Spec& s) {
  // Spec order T, min_cutoff, beta, d_cutoff; the core's min_cutoff, beta, d_cutoff, T.
  return qsmf::OneEuroParams<R>{at<R>(s, 1), at<R>(s, 2), at<R>(s, 3), at<R>(s, 0)};
}

template <class R> qsmf::KalmanCVParams<R> kalman_params(const Spec& s) {
  return qsmf::KalmanCVParams<R>::from_ratio(at<R>(s, 0), at<R>(s, 1));
}

template <class R> qsmf::VelocityStageParams<R> stage_params(const Spec& s) {
  return qsmf::VelocityStageParams<R>{{at<R>(s, 0), at<R>(s, 1), at<R>(s, 3)}, at<R>(s, 2)};
}

// Spec order F, alpha, ratio, gate, T.
template <class R> qsmf::GatedStageParams<R> gated_params(const Spec& s) {
  return qsmf::GatedStageParams<R>{
      {at<R>(s, 0), at<R>(s, 1), at<R>(s, 4)}, at<R>(s, 2), at<R>(s, 3)};
}

template <class R> using AutoOf = qsmf::AutoFilter<R, auto_candidates>;

// The parameters in auto_param's order; F_start 0 (its default) is qsmf::auto_start_F of the
// range.
template <class R> qsmf::AutoParams<R> auto_params(const Spec& s) {
  using namespace auto_param;
  qsmf::AutoParams<R> p{
      {at<R>(s, F_start), at<R>(s, alpha), at<R>(s, T)}, at<R>(s, F_min), at<R>(s, F_max)};
  p.ratio = at<R>(s, ladder);
  p.memory_s = at<R>(s, memory_s);
  p.margin = at<R>(s, margin);
  p.objective =
      s.values[objective] == 1 ? qsmf::AutoObjective::derivative : qsmf::AutoObjective::value;
  if (s.values[F_start] == 0 && s.values[F_min] > 0 && s.values[F_max] > 0)
    p.start.F = R(qsmf::auto_start_F(s.values[F_min], s.values[F_max], p.objective));
  p.adapt_alpha = s.values[adapt_alpha] == 1;
  p.search = s.values[search] == 1   ? qsmf::AutoSearch::hill
             : s.values[search] == 0 ? qsmf::AutoSearch::ladder
                                     : qsmf::AutoSearch::automatic;
  return p;
}

// A choice (objective, adapt_alpha, search) is one of its values, 0, 1 (or 2); anything else is
// no choice.
bool choices_ok(const Spec& s) {
  for (size_t i = 0; i < s.values.size(); ++i)
    if (choice_count(params(s.kind)[i]) > 0 &&
        choice_name(params(s.kind)[i], s.values[i]) == nullptr)
      return false;
  return true;
}

template <class R> qsmf::ButterworthParams<R> butterworth_params(const Spec& s) {
  return qsmf::ButterworthParams<R>{at<R>(s, 0), at<R>(s, 1)};
}

void require_version(const Spec& s) {
  if (!has_version(s.kind, s.type)) throw NoVersion(no_version_message(s, python_style));
}

template <class R> Status check_float(const Spec& s) {
  switch (s.kind) {
    case Kind::qsmf:
    case Kind::esds_be:
    case Kind::esds_euler:
    case Kind::esds_rk4: return qsmf::Filter<R>::check(sliding<R>(s));
    case Kind::butterworth: return qsmf::Butterworth<R>::check(butterworth_params<R>(s));
    case Kind::median: return MedianOf<R>::check(median_params(s));
    case Kind::one_euro: return qsmf::OneEuro<R>::check(one_euro_params<R>(s));
    case Kind::kalman: return qsmf::KalmanCV<R>::check(kalman_params<R>(s));
    case Kind::velocity_stage: return qsmf::VelocityStage<R>::check(stage_params<R>(s));
    case Kind::gated_stage: return qsmf::GatedStage<R>::check(gated_params<R>(s));
    case Kind::auto_: return AutoOf<R>::check(auto_params<R>(s));
  }
  return Status::bad_param;
}

template <class Qt> Status check_fixed(const Spec& s) {
  switch (s.kind) {
    case Kind::qsmf:
    case Kind::esds_be: return qsmf::FixedFilter<Qt>::check(sliding<double>(s));
    case Kind::butterworth: return qsmf::Butterworth<Qt>::check({s.values[0], s.values[1]});
    case Kind::median: return MedianOf<Qt>::check(median_params(s));
    default: return Status::bad_param;  // has_version() said no before this
  }
}

template <class S, class Flt> std::unique_ptr<AnyFilter> box(const Flt& f) {
  return std::make_unique<Box<S, Flt>>(f);
}

template <class R> std::unique_ptr<AnyFilter> make_float(const Spec& s) {
  switch (s.kind) {
    case Kind::qsmf:
    case Kind::esds_be: return box<R>(qsmf::Filter<R>{sliding<R>(s)});
    case Kind::esds_euler: return box<R>(qsmf::EsdsEuler<R>{sliding<R>(s)});
    case Kind::esds_rk4: return box<R>(qsmf::EsdsRk4<R>{sliding<R>(s)});
    case Kind::butterworth: return box<R>(qsmf::Butterworth<R>{butterworth_params<R>(s)});
    case Kind::median: return box<R>(MedianOf<R>{median_params(s)});
    case Kind::one_euro: return box<R>(qsmf::OneEuro<R>{one_euro_params<R>(s)});
    case Kind::kalman: return box<R>(qsmf::KalmanCV<R>{kalman_params<R>(s)});
    case Kind::velocity_stage: return box<R>(qsmf::VelocityStage<R>{stage_params<R>(s)});
    case Kind::gated_stage: return box<R>(qsmf::GatedStage<R>{gated_params<R>(s)});
    case Kind::auto_: return box<R>(AutoOf<R>{auto_params<R>(s)});
  }
  return nullptr;
}

template <class Qt> std::unique_ptr<AnyFilter> make_fixed(const Spec& s) {
  switch (s.kind) {
    case Kind::qsmf:
    case Kind::esds_be: return box<Qt>(qsmf::Filter<Qt>{sliding<double>(s)});
    case Kind::butterworth: return box<Qt>(qsmf::Butterworth<Qt>{{s.values[0], s.values[1]}});
    case Kind::median: return box<Qt>(MedianOf<Qt>{median_params(s)});
    default: return nullptr;  // has_version() said no before this
  }
}

}  // namespace

Status check(const Spec& s) {
  require_version(s);
  if (s.values.size() != params(s.kind).size() || !choices_ok(s)) return Status::bad_param;
  switch (s.type) {
    case NumberType::f64: return check_float<double>(s);
    case NumberType::f32: return check_float<float>(s);
    case NumberType::q16_16: return check_fixed<qsmf::q16_16>(s);
    case NumberType::q8_24: return check_fixed<qsmf::q8_24>(s);
    case NumberType::q24_8: return check_fixed<qsmf::q24_8>(s);
    case NumberType::q1_15: return check_fixed<qsmf::q1_15>(s);
  }
  return Status::bad_param;
}

std::unique_ptr<AnyFilter> make_filter(const Spec& s, Status* refused) {
  if (const Status st = check(s); st != Status::ok) {
    if (refused != nullptr) *refused = st;
    return nullptr;
  }
  switch (s.type) {
    case NumberType::f64: return make_float<double>(s);
    case NumberType::f32: return make_float<float>(s);
    case NumberType::q16_16: return make_fixed<qsmf::q16_16>(s);
    case NumberType::q8_24: return make_fixed<qsmf::q8_24>(s);
    case NumberType::q24_8: return make_fixed<qsmf::q24_8>(s);
    case NumberType::q1_15: return make_fixed<qsmf::q1_15>(s);
  }
  return nullptr;
}

}  // namespace qsmf::registry
