// qsmf.decode(frames, config, channel): one channel of a qsmf-node config over a frame array (what
// read_candump returns), through the HAL's own Channel<Codec>: the samples its filter sees (u and
// dt, for qsmf.filter and qsmf.tune) and the filter's outputs (x1, x2), one row per frame the node
// routes to that channel.
//
// The Channel does not hand out the codec's sample, so a second decoder and codec, built from the
// same Config, run beside it on the same frames (as Channel::on_frame drives them); each frame's
// reject reason and sample kind must agree with the Channel's event, or decode raises.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#include <type_traits>
#include <vector>

#include "bindings.hpp"
#include "channel_config.hpp"  // qsmf::node_lib: how qsmf-node builds a channel
#include "config.hpp"          // qsmf::node_lib: qsmf-node's config parser
#include "frames.hpp"
#include "qsmf/hal/channel.hpp"
#include "qsmf/q.hpp"

namespace qsmf::python {
namespace {

namespace py = pybind11;

struct Row {
  int64_t frame = 0;  // index into the frames given
  double t = 0;
  uint8_t reject = 0;  // hal::Reject
  uint32_t lost = 0;
  uint8_t kind = 0;                                     // hal::SampleKind
  double u = std::numeric_limits<double>::quiet_NaN();  // the sample (NaN: none, or a hold)
  double dt = std::numeric_limits<double>::quiet_NaN();
  double x1 = 0, x2 = 0;  // the channel's filter after this frame, in the codec's units
  bool published = false;
};

// The period Channel::step gives the filter for sample s, in the filter's own type.
template <class V> double period_of(const hal::Sample<V>& s, double T) {
  if constexpr (is_q<V>) {
    return T;  // fixed point steps at the nominal T only
  } else {
    if (s.dt_us != 0) return double(V(s.dt_us) * V(1e-6));
    if (s.periods > 1) return double(V(s.periods) * V(T));
    return double(V(T));
  }
}

// One routed frame through the Channel and through its mirror. Flt: the channel's filter,
// qsmf::Filter<V>, or its AutoFilter for F = auto.
template <class Codec, class Flt> class Run {
  using Ch = hal::Channel<Codec, Flt>;
  using V = typename Codec::value_type;

 public:
  explicit Run(const typename Ch::Config& k) : k_(k), ch_(k), dec_(k.decoder), codec_(k.codec) {}
  const char* setup_error() const { return ch_.setup_error(); }

  bool frame(const hal::CanFrame& in, uint64_t rx_us, Row& r) {
    hal::CanFrame out;
    const hal::ChannelEvent ev = ch_.on_frame(in, rx_us, out);
    const auto d = dec_.decode(in);
    hal::SampleKind kind = hal::SampleKind::none;
    if (!d.ok()) {
      if (d.reject == hal::Reject::out_of_range) codec_.resync(d.msg, rx_us);
    } else {
      const hal::Sample<V> s = codec_.update(d.msg, d.lost, rx_us);
      kind = s.kind;
      if (s.kind == hal::SampleKind::sample) {
        r.u = double(hal::Scale<V>::to_real(s.value));  // as Channel::value()
        r.dt = period_of(s, k_.codec.T);
      } else if (s.kind == hal::SampleKind::hold) {
        r.dt = period_of(s, k_.codec.T);
      }
    }
    if (ev.reject != d.reject || ev.kind != kind || ev.lost != d.lost) return false;
    r.reject = uint8_t(ev.reject);
    r.lost = ev.lost;
    r.kind = uint8_t(ev.kind);
    r.x1 = ch_.value();
    r.x2 = ch_.derivative();
    r.published = ev.published;
    return true;
  }

 private:
  typename Ch::Config k_;
  Ch ch_;
  typename Codec::decoder_type dec_;
  Codec codec_;
};

// The Channel::Config exactly as qsmf-node builds it (channel_config.hpp owns the mapping).
template <class Codec, class Flt>
typename hal::Channel<Codec, Flt>::Config config_of(const node::ChannelConfig& c) {
  using V = typename Codec::value_type;
  if constexpr (std::is_same_v<Codec, hal::EncoderCodec<V>>)
    return node::encoder_config<V, Flt>(c);
  else
    return node::ultrasonic_config<V, Flt>(c);
}

template <class Codec, class Flt>
std::string run_channel(const node::ChannelConfig& c, const std::vector<hal::CanFrame>& frames,
                        const std::vector<int64_t>& routed, const std::vector<uint64_t>& rx_us,
                        const std::vector<double>& t, std::vector<Row>& rows) {
  Run<Codec, Flt> run(config_of<Codec, Flt>(c));
  if (run.setup_error() != nullptr) return run.setup_error();
  rows.resize(routed.size());
  for (size_t i = 0; i < routed.size(); ++i) {
    const size_t j = size_t(routed[i]);
    rows[i].frame = routed[i];
    rows[i].t = t[j];
    if (!run.frame(frames[j], rx_us[j], rows[i]))
      return "internal error: the decoder beside the channel disagrees at frame " +
             std::to_string(j);
  }
  return {};
}

template <class V, class Flt>
std::string run_sensor(const node::ChannelConfig& c, const std::vector<hal::CanFrame>& frames,
                       const std::vector<int64_t>& routed, const std::vector<uint64_t>& rx_us,
                       const std::vector<double>& t, std::vector<Row>& rows) {
  if (c.sensor == node::Sensor::encoder)
    return run_channel<hal::EncoderCodec<V>, Flt>(c, frames, routed, rx_us, t, rows);
  return run_channel<hal::UltrasonicCodec<V>, Flt>(c, frames, routed, rx_us, t,
                                                   rows);  // dbc: refused above
}

// The node's filter for the channel: F = auto's AutoFilter (float, double) or qsmf::Filter.
template <class V>
std::string run_policy(const node::ChannelConfig& c, const std::vector<hal::CanFrame>& frames,
                       const std::vector<int64_t>& routed, const std::vector<uint64_t>& rx_us,
                       const std::vector<double>& t, std::vector<Row>& rows) {
  if constexpr (!is_q<V>)
    if (c.F_auto) return run_sensor<V, node::AutoFilterOf<V>>(c, frames, routed, rx_us, t, rows);
  return run_sensor<V, qsmf::Filter<V>>(c, frames, routed, rx_us, t, rows);
}

const char* dtype_of(node::Policy p) {
  switch (p) {
    case node::Policy::f32: return "float32";
    case node::Policy::f64: return "float64";
    case node::Policy::fixed: return "q16_16";
  }
  return "?";
}

template <class T, class F> py::array_t<T> column(const std::vector<Row>& rows, F get) {
  py::array_t<T> a(py::ssize_t(rows.size()));
  T* p = a.mutable_data();
  for (size_t i = 0; i < rows.size(); ++i) p[i] = get(rows[i]);
  return a;
}

py::dict decode(const py::array& frames_in, const py::object& config_path,
                const std::string& channel) {
  if (!frames_in.dtype().is(frame_dtype()) && !frames_in.dtype().equal(frame_dtype()))
    throw py::type_error(
        "frames: expected an array of qsmf.frame_dtype (what read_candump "
        "returns), got dtype " +
        py::str(frames_in.dtype()).cast<std::string>());
  if (frames_in.ndim() != 1)
    throw py::type_error("frames: expected a 1-D array, got " + std::to_string(frames_in.ndim()) +
                         " dimensions");
  const std::string path =
      py::module_::import("os").attr("fsdecode")(config_path).cast<std::string>();
  node::NodeConfig cfg;
  std::string error;
  if (!node::load_config(path, cfg, error)) throw py::value_error(error);
  const node::ChannelConfig* ch = nullptr;
  std::string names;
  for (const node::ChannelConfig& c : cfg.channels) {
    if (c.name == channel) ch = &c;
    names += (names.empty() ? "'" : ", '") + c.name + "'";
  }
  if (ch == nullptr)
    throw py::value_error(path + ": no [channel " + channel + "] (the channels are " +
                          (names.empty() ? std::string("none") : names) + ")");
  if (ch->sensor == node::Sensor::dbc)
    throw py::value_error(path + ": [channel " + channel +
                          "] is a sensor = dbc channel, which qsmf.decode does not run yet "
                          "(qsmf-filter --candump LOG --dbc FILE --signal M.S does)");

  const py::array frames = py::array::ensure(frames_in, py::array::c_style);
  const size_t n = size_t(frames.size());
  const auto* fr = static_cast<const FrameRow*>(frames.data());
  std::vector<hal::CanFrame> cf(n);
  std::vector<uint64_t> rx_us(n);
  std::vector<double> t(n);
  std::vector<int64_t> routed;
  std::vector<Row> rows;
  {
    py::gil_scoped_release nogil;
    // Routed as qsmf::node::Node::on_frame routes: error frames never; the channel whose input
    // has the frame's identifier and format, else the first whose identifier number it has
    // (its decoder then says wrong_format).
    for (size_t i = 0; i < n; ++i) {
      hal::CanFrame& f = cf[i];
      f.id = fr[i].id;
      f.extended = fr[i].extended;
      f.rtr = fr[i].rtr;
      f.error = fr[i].error;
      f.fd = fr[i].fd;
      f.fd_flags = fr[i].fd_flags;
      f.len = fr[i].len;
      std::memcpy(f.data, fr[i].data, sizeof f.data);
      // The node's clock: int64 nanoseconds from the log's fields, then / 1000.
      const int64_t t_ns = int64_t(fr[i].seconds) * 1000000000 + int64_t(fr[i].micros) * 1000;
      rx_us[i] = uint64_t(t_ns < 0 ? 0 : t_ns / 1000);
      t[i] = fr[i].t;
      if (f.error) continue;
      const node::ChannelConfig* to = nullptr;
      for (const node::ChannelConfig& c : cfg.channels)
        if (c.input.id == f.id && c.input.extended == f.extended) {
          to = &c;
          break;
        }
      if (to == nullptr)
        for (const node::ChannelConfig& c : cfg.channels)
          if (c.input.id == f.id) {
            to = &c;
            break;
          }
      if (to == ch) routed.push_back(int64_t(i));
    }
    switch (ch->policy) {
      case node::Policy::f32: error = run_policy<float>(*ch, cf, routed, rx_us, t, rows); break;
      case node::Policy::f64: error = run_policy<double>(*ch, cf, routed, rx_us, t, rows); break;
      case node::Policy::fixed: error = run_policy<q16_16>(*ch, cf, routed, rx_us, t, rows); break;
    }
  }
  if (!error.empty())
    throw py::value_error(path + ":" + std::to_string(ch->line) + ": [channel " + ch->name +
                          "]: " + error);

  py::dict d;
  d["frame"] = column<int64_t>(rows, [](const Row& r) { return r.frame; });
  d["t"] = column<double>(rows, [](const Row& r) { return r.t; });
  d["reject"] = column<uint8_t>(rows, [](const Row& r) { return r.reject; });
  d["lost"] = column<uint32_t>(rows, [](const Row& r) { return r.lost; });
  d["kind"] = column<uint8_t>(rows, [](const Row& r) { return r.kind; });
  d["u"] = column<double>(rows, [](const Row& r) { return r.u; });
  d["dt"] = column<double>(rows, [](const Row& r) { return r.dt; });
  d["x1"] = column<double>(rows, [](const Row& r) { return r.x1; });
  d["x2"] = column<double>(rows, [](const Row& r) { return r.x2; });
  d["published"] = column<bool>(rows, [](const Row& r) { return r.published; });
  py::dict params;
  params["F"] = ch->F;
  params["alpha"] = ch->alpha;
  params["T"] = ch->T;
  params["dtype"] = dtype_of(ch->policy);
  params["start_at_first_sample"] = ch->start_at_first_sample;
  params["from_timestamps"] = ch->from_timestamps;
  params["F_auto"] = ch->F_auto;  // F is then the first F; the range:
  if (ch->F_auto) {
    params["F_min"] = ch->F_min;
    params["F_max"] = ch->F_max;
  }
  d["params"] = params;
  return d;
}

py::tuple reject_names() {
  py::list l;
  for (int i = 0; i < hal::reject_reason_count; ++i)
    l.append(i == 0 ? std::string("") : std::string(hal::reject_reason(hal::Reject(i)).key));
  return py::tuple(l);
}

}  // namespace

void bind_decode(py::module_& m) {
  m.def("_decode", &decode, py::arg("frames"), py::arg("config"), py::arg("channel"));
  m.attr("_reject_names") = reject_names();
}

}  // namespace qsmf::python
