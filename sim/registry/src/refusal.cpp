// describe(): which parameter a refusal is about, in the front end's spelling, then the core's
// reason. The choice of parameter is made once here for every front end.
#include <cmath>
#include <cstdint>
#include <initializer_list>

#include "qsmf/comparators/kalman_cv.hpp"
#include "qsmf/hal/host/number_text.hpp"
#include "qsmf/registry/make_filter.hpp"

namespace qsmf::registry {

std::string shortest(double x) { return hal::shortest_double_text(x); }

namespace {

class Words {
 public:
  Words(const Spec& s, const Style& st) : s_(s), st_(st), texts_(s.texts) {}

  bool given(size_t i) const { return texts_.empty() || !texts_[i].empty(); }

  std::string value(size_t i) const {
    const ParamInfo& p = params(s_.kind)[i];
    if (const char* name = choice_name(p, s_.values[i])) return name;
    if (!texts_.empty() && !texts_[i].empty()) return texts_[i];
    if (params(s_.kind)[i].integer) return std::to_string(int64_t(s_.values[i]));
    return shortest(s_.values[i]);
  }

  // One parameter: "--F 0" / "F=0"; one the user did not give shows its default.
  std::string one(size_t i) const {
    const ParamInfo& p = params(s_.kind)[i];
    const std::string t =
        st_.options ? option_name(p) + " " + value(i) : std::string(p.name) + "=" + value(i);
    return given(i) ? t : t + " (default)";
  }

  // Every parameter given: "--F 1e300 --alpha 4 --T 1e10" / "F=1e+300, alpha=4, T=1e+10".
  std::string all() const {
    std::string t;
    for (size_t i = 0; i < s_.values.size(); ++i) {
      if (!given(i)) continue;
      if (!t.empty()) t += st_.options ? " " : ", ";
      t += one(i);
    }
    return t;
  }

  std::string typed_all() const {
    return std::string(st_.type_label) + (st_.options ? name(s_.type) : dtype(s_.type)) + " with " +
           all();
  }

 private:
  const Spec& s_;
  const Style& st_;
  const std::vector<std::string>& texts_;
};

// The Kalman filter's ratio with T, as the stages check it (KalmanCV's domain).
bool ratio_ok(double ratio, double T) {
  return qsmf::KalmanCV<double>::check(qsmf::KalmanCVParams<double>::from_ratio(ratio, T)) ==
         qsmf::Status::ok;
}

// Kind auto: the parameters each status is about (auto_param's indices).
std::string auto_culprit(const Spec& s, qsmf::Status st, const Words& w) {
  using namespace auto_param;
  auto some = [&](std::initializer_list<size_t> is) {
    std::string t;
    for (size_t i : is) {
      if (!w.given(i) && i != F_start) continue;
      if (i == F_start && s.values[F_start] == 0) continue;  // the middle of the range
      t += (t.empty() ? "" : " with ") + w.one(i);
    }
    return t;
  };
  switch (st) {
    case Status::bad_F:  // the core's reason is F's alone: say the order too
      return some({F_start, F_min, F_max}) + " (0 < F_min <= F_start <= F_max)";
    case Status::bad_range: return some({F_min, F_max, alpha, T});
    case Status::bad_param:
      // The hill search takes neither (AutoParams' check): name the pair, and why.
      if (s.values[search] == 1 && (s.values[objective] == 1 || s.values[adapt_alpha] == 1))
        return w.one(search) + " with " +
               w.one(s.values[objective] == 1 ? objective : adapt_alpha) +
               " (the hill search scores the value at a fixed alpha)";
      return some({ladder, memory_s, margin, objective, adapt_alpha, search, T});
    default: return "";
  }
}

std::string culprit(const Spec& s, qsmf::Status st, const Words& w) {
  if (s.kind == Kind::auto_)
    if (std::string t = auto_culprit(s, st, w); !t.empty()) return t;
  const size_t T = T_index(s.kind);
  switch (st) {
    case Status::bad_F: return w.one(0);
    case Status::bad_alpha: return w.one(1);
    case Status::bad_T: return w.one(T);
    case Status::bad_range: return w.all();
    case Status::fixed_overflow:
    case Status::fixed_resolution: return w.typed_all();
    case Status::bad_cutoff:
      if (s.kind == Kind::one_euro) {
        // Both cutoffs have the same rule, 0 < f < 1/(2T): name the one that breaks it.
        const double nyquist = 0.5 / s.values[0];
        const bool min_ok = s.values[1] > 0 && s.values[1] < nyquist;
        return (min_ok ? w.one(3) : w.one(1)) + " with " + w.one(0);
      }
      return w.one(0) + " with " + w.one(1);
    case Status::bad_window:
      return w.one(0) + " (at most " + std::to_string(median_capacity) + " here)";
    case Status::bad_param:
      if (s.kind == Kind::velocity_stage) return w.one(2) + " with " + w.one(3);  // ratio, T
      if (s.kind == Kind::gated_stage)  // GatedStage::check: the ratio with T first, then the gate
        return ratio_ok(s.values[2], s.values[4]) ? w.one(3) : w.one(2) + " with " + w.one(4);
      return s.kind == Kind::one_euro ? w.one(2) : w.all();
    case Status::unstable_coeffs: return w.one(0) + " with " + w.one(1);
    case Status::bad_lane:  // the bank's (Bank::set), never a filter's here
    case Status::ok: break;
  }
  return w.all();
}

}  // namespace

std::string describe(const Spec& s, qsmf::Status st, const Style& style) {
  if (s.values.size() != params(s.kind).size())  // check() says bad_param; name no parameter
    return "invalid parameters: " + std::to_string(s.values.size()) + " values for " +
           name(s.kind) + ", which takes " + std::to_string(params(s.kind).size());
  std::string what = culprit(s, st, Words(s, style));
  if (s.type == NumberType::f32 && st != Status::bad_window) what += style.float_suffix;
  return "invalid parameter: " + what + ": " + qsmf::to_string(st);
}

std::string no_version_message(const Spec& s, const Style& style) {
  if (style.options)
    return std::string("--filter ") + name(s.kind) + " is not available with --type " +
           name(s.type) + " (it has no fixed-point version; use --type double or float)";
  return std::string("dtype ") + dtype(s.type) + ": " + identifier(s.kind) +
         " has no fixed-point version (use float64 or float32)";
}

}  // namespace qsmf::registry
