#include "qsmf/sim/scenario.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "qsmf/sim/sensors.hpp"
#include "qsmf/sim/text.hpp"

namespace qsmf::sim {

double Scenario::F() const { return F_fixed > 0 ? F_fixed : F_auto; }

Scenario parse_scenario(const std::string& text, const std::string& origin) {
  Scenario s;
  s.file = origin;
  {
    const std::filesystem::path p(origin);
    s.name = p.stem().string();
  }
  std::istringstream in(text);
  std::string line;
  int lineno = 0;
  bool have_signal = false;
  while (std::getline(in, line)) {
    ++lineno;
    const size_t hash = line.find('#');
    if (hash != std::string::npos) line.erase(hash);
    line = trim(line);
    if (line.empty()) continue;
    const size_t eq = line.find('=');
    const std::string where = origin + ":" + std::to_string(lineno);
    if (eq == std::string::npos)
      throw std::runtime_error(where + ": expected 'key = value', got '" + line + "'");
    const std::string key = trim(line.substr(0, eq));
    const std::string val = trim(line.substr(eq + 1));
    const std::string kw = where + ": " + key;
    try {
      auto num = [&] { return parse_double(val, kw); };
      auto positive = [&] {
        const double v = num();
        if (!(v > 0) || !std::isfinite(v))
          throw std::invalid_argument(kw + ": must be finite and > 0");
        return v;
      };
      if (key == "name")
        s.name = val;
      else if (key == "description")
        s.description = val;
      else if (key == "units")
        s.units = val;
      else if (key == "T")
        s.T = positive();
      else if (key == "duration")
        s.duration = positive();
      else if (key == "seed")
        s.seed = uint64_t(parse_int(val, kw));
      else if (key == "signal") {
        s.signal = Signal::parse(val);
        s.signal_text = val;
        have_signal = true;
      } else if (key == "sensor") {
        if (val == "none")
          s.sensor = SensorKind::none;
        else if (val == "ultrasonic")
          s.sensor = SensorKind::ultrasonic;
        else if (val == "encoder")
          s.sensor = SensorKind::encoder;
        else
          throw std::invalid_argument(kw + ": '" + val + "' is not none, ultrasonic or encoder");
      } else if (key == "range_max")
        s.range_max = positive();
      else if (key == "temperature_c")
        s.temperature_c = num();
      else if (key == "no_echo") {
        if (val == "zero" || val == "0")
          s.no_echo = NoEcho::zero;
        else if (val == "max")
          s.no_echo = NoEcho::max;
        else
          throw std::invalid_argument(kw + ": '" + val + "' is not zero or max");
      } else if (key == "counts_per_rev") {
        const long long c = parse_int(val, kw);
        if (c < 1 || c > 0x7FFFFFFF) throw std::invalid_argument(kw + ": must be in 1..2^31-1");
        s.counts_per_rev = uint32_t(c);
      } else if (key == "encoder_output") {
        if (val == "velocity")
          s.encoder_output = EncoderOutput::velocity;
        else if (val == "angle")
          s.encoder_output = EncoderOutput::angle;
        else
          throw std::invalid_argument(kw + ": '" + val + "' is not velocity or angle");
      } else if (key == "noise")
        s.noise.push_back(NoiseModel::parse(val, kw));
      else if (key == "input_noise")
        s.input_noise.push_back(NoiseModel::parse(val, kw));
      else if (key == "F") {
        if (val == "auto")
          s.F_fixed = 0;
        else
          s.F_fixed = positive();
      } else if (key == "F_margin")
        s.F_margin = positive();
      else if (key == "alpha") {
        s.alpha = num();
        if (!(s.alpha >= 1)) throw std::invalid_argument(kw + ": alpha must be >= 1");
      } else if (key == "settle") {
        s.settle = num();
        if (!(s.settle >= 0)) throw std::invalid_argument(kw + ": must be >= 0");
      } else if (key == "max_lag")
        s.max_lag = positive();
      else if (key == "settle_band")
        s.settle_band = positive();
      else if (key == "zoom") {
        const auto w = words(val);
        if (w.size() != 2) throw std::invalid_argument(kw + ": zoom takes two times, t0 t1");
        s.zoom_t0 = parse_double(w[0], kw);
        s.zoom_t1 = parse_double(w[1], kw);
        if (!(s.zoom_t0 < s.zoom_t1)) throw std::invalid_argument(kw + ": zoom needs t0 < t1");
      } else {
        throw std::invalid_argument(kw + ": unknown key");
      }
    } catch (const std::invalid_argument& e) {
      const std::string m = e.what();
      throw std::runtime_error(m.rfind(where, 0) == 0 ? m : kw + ": " + m);
    }
  }
  if (!have_signal) throw std::runtime_error(origin + ": no 'signal =' line");
  if (s.sensor == SensorKind::ultrasonic && s.range_max <= 0)
    throw std::runtime_error(origin +
                             ": sensor = ultrasonic needs range_max (the sensor's maximum)");
  if (s.duration == 0) s.duration = s.signal.duration();
  if (!(s.duration >= s.T))
    throw std::runtime_error(origin + ": duration is shorter than one sample");
  return s;
}

Scenario load_scenario(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw std::runtime_error(path + ": cannot open scenario file");
  std::stringstream ss;
  ss << f.rdbuf();
  return parse_scenario(ss.str(), path);
}

std::vector<std::string> scenario_files(const std::string& dir) {
  std::vector<std::string> out;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(dir, ec))
    if (e.path().extension() == ".ini") out.push_back(e.path().string());
  if (ec) throw std::runtime_error(dir + ": cannot list scenarios: " + ec.message());
  std::sort(out.begin(), out.end());
  return out;
}

Trace build_trace(Scenario& s) {
  const size_t n = size_t(std::floor(s.duration / s.T + 1e-9)) + 1;
  Trace tr;
  tr.T = s.T;
  tr.t.resize(n);
  std::vector<double> x(n), v(n), a(n), j(n);
  for (size_t k = 0; k < n; ++k) {
    tr.t[k] = double(k) * s.T;
    const Sample3 q = s.signal.at(tr.t[k]);
    x[k] = q.x;
    v[k] = q.v;
    a[k] = q.a;
  }
  // Jerk by central difference of the analytic acceleration (only the velocity-input encoder
  // case needs it, as the second derivative of its truth).
  const double h = s.T * 1e-3;
  for (size_t k = 0; k < n; ++k)
    j[k] = (s.signal.at(tr.t[k] + h).a - s.signal.at(tr.t[k] - h).a) / (2 * h);

  std::vector<double> phys = x;
  std::vector<uint8_t> missing(n, 0);
  NoiseCounts counts;
  for (size_t i = 0; i < s.noise.size(); ++i) {
    Rng rng(substream_seed(s.seed, i));
    apply_noise(s.noise[i], rng, s.range_max, s.T, phys, missing, counts);
  }

  // The sensor turns the physical quantity into what the filter sees.
  const bool velocity_input =
      s.sensor == SensorKind::encoder && s.encoder_output == EncoderOutput::velocity;
  if (velocity_input) {
    tr.truth = v;
    tr.truth_d = a;
    tr.truth_dd = j;
  } else {
    tr.truth = x;
    tr.truth_d = v;
    tr.truth_dd = a;
  }
  // First pass: what the sensor measures, decoded, before any noise on the decoded input.
  const UltrasonicModel um{s.temperature_c, s.range_max, s.no_echo == NoEcho::max, s.T};
  const EncoderModel em{s.counts_per_rev, s.T, velocity_input};
  std::vector<double> u(n);
  switch (s.sensor) {
    case SensorKind::none:
      for (size_t k = 0; k < n; ++k) u[k] = missing[k] ? std::nan("") : phys[k];
      break;
    case SensorKind::ultrasonic:
      for (size_t k = 0; k < n; ++k) {
        const uint32_t us = missing[k] ? UltrasonicModel::no_echo_us : um.encode(phys[k]);
        u[k] = us == UltrasonicModel::no_echo_us ? (um.no_echo_reads_max ? s.range_max : 0.0)
                                                 : um.c() * 5e-5 * double(us);
      }
      break;
    case SensorKind::encoder: {
      const double deg_per_count = 360.0 / double(s.counts_per_rev);
      uint32_t prev = em.encode_angle(phys[0]);  // the priming frame, one period before sample 0
      for (size_t k = 0; k < n; ++k) {
        const uint32_t c = em.encode_angle(phys[k]);
        u[k] = velocity_input ? double(hal::count_delta(c, prev)) * deg_per_count / s.T
                              : double(hal::count_delta(c, 0u)) * deg_per_count;
        prev = c;
      }
      break;
    }
  }

  // Noise on the decoded input; then the frames are made from it and decoded once more by the
  // HAL's codec, so that u is exactly what the frames in tr.raw decode to (the HIL driver plays
  // tr.raw and qsmf-node decodes it with the same codec).
  std::vector<uint8_t> missing2(n, 0);
  for (size_t i = 0; i < s.input_noise.size(); ++i) {
    Rng rng(substream_seed(s.seed, 1000 + i));
    apply_noise(s.input_noise[i], rng, s.range_max, s.T, u, missing2, counts);
  }
  switch (s.sensor) {
    case SensorKind::none:
      for (size_t k = 0; k < n; ++k)
        if (missing2[k]) u[k] = std::nan("");
      break;
    case SensorKind::ultrasonic: {
      tr.raw_kind = RawKind::ultrasonic_echo_us;
      tr.raw.resize(n);
      hal::UltrasonicCodec<double> codec{um.codec_config()};
      if (codec.status() != hal::CodecStatus::ok)
        throw std::runtime_error(s.file + ": the HAL refuses this ultrasonic configuration");
      for (size_t k = 0; k < n; ++k) {
        // A missing echo stays a missing echo (it is not the distance 0 or 80 cm echoing back).
        const bool none = missing[k] || missing2[k] || std::isnan(u[k]);
        tr.raw[k] = none ? UltrasonicModel::no_echo_us : um.encode(u[k]);
        hal::UltrasonicMsg m;
        m.echo_us = uint16_t(tr.raw[k]);
        m.alive = uint8_t(k);
        u[k] = codec.update(m, 0).value;
      }
      break;
    }
    case SensorKind::encoder: {
      tr.raw_kind = RawKind::encoder_count;
      hal::EncoderCodec<double> codec{em.codec_config()};
      if (codec.status() != hal::CodecStatus::ok)
        throw std::runtime_error(s.file + ": the HAL refuses this encoder configuration");
      std::vector<uint32_t> c;
      if (velocity_input) {
        // Integrate the (possibly disturbed) velocity back into counts, after a priming frame.
        uint32_t cur = em.encode_angle(phys[0]);
        c.push_back(cur);
        for (size_t k = 0; k < n; ++k) {
          const double steps =
              std::isnan(u[k]) ? 0.0 : u[k] * s.T * double(s.counts_per_rev) / 360.0;
          cur = uint32_t(cur + uint32_t(int64_t(std::llround(steps))));
          c.push_back(cur);
        }
        tr.raw_lead = 1;
      } else {
        for (size_t k = 0; k < n; ++k) c.push_back(em.encode_angle(std::isnan(u[k]) ? 0.0 : u[k]));
      }
      tr.raw = c;
      size_t k = 0;
      for (size_t i = 0; i < c.size(); ++i) {
        hal::EncoderMsg m;
        m.count = c[i];
        m.alive = uint8_t(i);
        const hal::Sample<double> smp = codec.update(m, 0);
        if (smp.kind == hal::SampleKind::sample) u[k++] = smp.value;
      }
      if (k != n)
        throw std::logic_error("encoder codec produced " + std::to_string(k) + " samples for " +
                               std::to_string(n));
      break;
    }
  }
  tr.u = std::move(u);

  // The tuning rule for F, from the truth only (never from the scores).
  double amax = 0;
  for (size_t k = 0; k < n; ++k) amax = std::fmax(amax, std::fabs(tr.truth_dd[k]));
  s.F_auto = s.F_margin * amax;
  if (s.F_fixed <= 0 && !(s.F_auto > 0))
    throw std::runtime_error(s.file +
                             ": F = auto, but the truth has no acceleration (constant or "
                             "steps only): give F a value");
  return tr;
}

}  // namespace qsmf::sim
