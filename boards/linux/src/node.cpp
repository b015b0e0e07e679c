// qsmf-node's logic: routing, counting, status frames, stale outputs. See node.hpp.
#include "node.hpp"

#include <stdio.h>

#include <iterator>

#include "channel_config.hpp"
#include "qsmf/hal/encode.hpp"
#include "qsmf/hal/frame_id_text.hpp"
#include "qsmf/q.hpp"

namespace qsmf::node {

struct ChannelHolder {
  virtual ~ChannelHolder() = default;
  virtual hal::ChannelInterface& get() = 0;
  virtual const char* setup_error() const = 0;
  virtual double value() const = 0;  // the concrete Channel's (not virtual in hal: see channel.hpp)
  virtual double derivative() const = 0;
  virtual ChannelTuning tuning() const = 0;
};

namespace {

template <class C> struct HolderOf final : ChannelHolder {
  C ch;
  template <class... Config> explicit HolderOf(const Config&... c) : ch(c...) {}
  hal::ChannelInterface& get() override { return ch; }
  const char* setup_error() const override { return ch.setup_error(); }
  double value() const override { return ch.value(); }
  double derivative() const override { return ch.derivative(); }
  ChannelTuning tuning() const override {
    if constexpr (requires { ch.filter().switches(); }) {  // F = auto
      const auto p = ch.filter().params();
      return ChannelTuning{true, double(p.F), double(p.alpha), ch.filter().switches()};
    } else {
      return ChannelTuning{};
    }
  }
};

template <class V, class Flt> std::unique_ptr<ChannelHolder> make_encoder(const ChannelConfig& c) {
  return std::make_unique<HolderOf<hal::Channel<hal::EncoderCodec<V>, Flt>>>(
      encoder_config<V, Flt>(c));
}

template <class V, class Flt>
std::unique_ptr<ChannelHolder> make_ultrasonic(const ChannelConfig& c) {
  return std::make_unique<HolderOf<hal::Channel<hal::UltrasonicCodec<V>, Flt>>>(
      ultrasonic_config<V, Flt>(c));
}

template <class V, class Flt> std::unique_ptr<ChannelHolder> make_dbc(const ChannelConfig& c) {
  if constexpr (requires(const Flt& f) { f.switches(); })  // an AutoFilter: its own params
    return std::make_unique<HolderOf<hal::DbcChannel<V, Flt>>>(dbc_config(c), auto_params(c));
  else
    return std::make_unique<HolderOf<hal::DbcChannel<V, Flt>>>(dbc_config(c));
}

// One channel of sensor kind c.sensor computing in V with the filter Flt. A new sensor kind is
// a make_<kind>() above and a case here.
template <class V, class Flt = qsmf::Filter<V>>
std::unique_ptr<ChannelHolder> make_for_sensor(const ChannelConfig& c) {
  switch (c.sensor) {
    case Sensor::encoder: return make_encoder<V, Flt>(c);
    case Sensor::ultrasonic: return make_ultrasonic<V, Flt>(c);
    case Sensor::dbc: return make_dbc<V, Flt>(c);
  }
  return nullptr;
}

// F = auto: an AutoFilter, float or double (the config refused policy fixed).
std::unique_ptr<ChannelHolder> make_channel(const ChannelConfig& c) {
  switch (c.policy) {
    case Policy::f32:
      return c.F_auto ? make_for_sensor<float, AutoFilterOf<float>>(c) : make_for_sensor<float>(c);
    case Policy::f64:
      return c.F_auto ? make_for_sensor<double, AutoFilterOf<double>>(c)
                      : make_for_sensor<double>(c);
    case Policy::fixed: return make_for_sensor<q16_16>(c);
  }
  return nullptr;
}

// Identifier clashes, on the identifiers the channels resolved (an output without output_id is
// the protocol's default for the sensor and mode): inputs unique and not the status id; an
// output on no input (on one vcan every socket hears every other: it would loop back), not the
// status id and not another channel's output. The first clash is reported at the line of the
// later channel; an output the config did not set asks for output_id.
bool check_identifiers(const NodeConfig& cfg, const std::vector<hal::FrameId>& outputs,
                       const std::string& filename, std::string& error) {
  auto id = [](hal::FrameId f) { return std::string(hal::frame_id_text(f).c_str()); };
  for (size_t i = 0; i < cfg.channels.size(); ++i) {
    const ChannelConfig& c = cfg.channels[i];
    const hal::FrameId out = outputs[i];
    const bool out_set = c.output != hal::FrameId{};
    auto clash = [&](const std::string& what) {
      error = filename + ":" + std::to_string(c.line) + ": [channel " + c.name + "]: " + what;
      return false;
    };
    // An output the config set is named by its key; a defaulted one asks for output_id.
    auto out_clash = [&](const std::string& if_set, const std::string& if_default) {
      return clash(out_set ? "output_id " + id(out) + " " + if_set
                           : "output " + id(out) + " " + if_default + " (set output_id)");
    };
    if (c.input == cfg.status_id)
      return clash("input_id " + id(c.input) + " is the node's status_id");
    for (size_t j = 0; j < i; ++j)
      if (cfg.channels[j].input == c.input &&
          !(c.sensor == Sensor::dbc && cfg.channels[j].sensor == Sensor::dbc))
        return clash("input_id " + id(c.input) + " is already channel '" + cfg.channels[j].name +
                     "''s input");
    for (size_t j = 0; j < cfg.channels.size(); ++j) {
      const std::string input_j = "is channel '" + cfg.channels[j].name + "''s input_id";
      if (cfg.channels[j].input == out)
        return out_clash(input_j + " (it would loop back)", input_j);
    }
    if (out == cfg.status_id)
      return out_clash("is the node's status_id", "is the node's status_id");
    for (size_t j = 0; j < i; ++j)
      if (outputs[j] == out)
        return out_clash("is already channel '" + cfg.channels[j].name + "''s output",
                         "is also channel '" + cfg.channels[j].name + "''s output");
  }
  return true;
}

void appendf(std::string& s, const char* fmt, auto... args) {
  char b[512];
  const int n = snprintf(b, sizeof b, fmt, args...);
  if (n > 0) s.append(b, size_t(n) < sizeof b ? size_t(n) : sizeof b - 1);
}

}  // namespace

Node::Node(const NodeConfig& cfg) : cfg_(cfg) {}
Node::~Node() = default;

std::unique_ptr<Node> Node::create(const NodeConfig& cfg, const std::string& filename,
                                   std::string& error) {
  std::unique_ptr<Node> n(new Node(cfg));
  n->owners_.reserve(cfg.channels.size());
  n->ch_.reserve(cfg.channels.size());
  for (const ChannelConfig& c : cfg.channels) {
    auto h = make_channel(c);
    if (const char* e = h->setup_error()) {
      error = filename + ":" + std::to_string(c.line) + ": [channel " + c.name + "]: " + e;
      return nullptr;
    }
    Slot s;
    s.ch = &h->get();
    s.input = c.input;
    s.stale_ns = int64_t(c.stale_timeout_ms) * 1000000;
    n->ch_.push_back(s);
    n->owners_.push_back(std::move(h));
  }
  std::vector<hal::FrameId> outputs;
  for (const Slot& s : n->ch_) outputs.push_back(s.ch->output_id());
  if (!check_identifiers(cfg, outputs, filename, error)) return nullptr;
  return n;
}

std::vector<hal::FrameId> Node::input_ids() const {
  std::vector<hal::FrameId> v;
  for (const Slot& s : ch_) v.push_back(s.input);
  return v;
}

std::vector<hal::FrameId> Node::output_ids() const {
  std::vector<hal::FrameId> v;
  for (const Slot& s : ch_) v.push_back(s.ch->output_id());
  if (cfg_.status_period_ms > 0) v.push_back(cfg_.status_id);
  return v;
}

void Node::start(int64_t now_ns) {
  start_ns_ = now_ns;
  latest_ns_ = now_ns;
  next_status_ns_ =
      cfg_.status_period_ms > 0 ? now_ns + int64_t(cfg_.status_period_ms) * 1000000 : INT64_MAX;
  for (Slot& s : ch_) {
    s.last_valid_ns = now_ns;
    s.next_stale_ns = s.stale_ns > 0 ? now_ns + s.stale_ns : INT64_MAX;
  }
}

void Node::on_frame(const hal::CanFrame& f, int64_t t_ns, Sink& out) {
  if (t_ns > latest_ns_) latest_ns_ = t_ns;
  if (f.error) {  // its id holds error classes, not an identifier: never routed to a channel
    ++c_.bus_errors;
    return;
  }
  // Every channel on the frame's identifier takes it (DBC channels may share a message: one per
  // signal); with none, a channel on the same number in the other format rejects it (its decoder
  // says wrong_format).
  bool routed = false;
  for (Slot& s : ch_)
    if (s.input.id == f.id && s.input.extended == f.extended) {
      deliver(s, f, t_ns, out);
      routed = true;
    }
  if (routed) return;
  for (Slot& s : ch_)
    if (s.input.id == f.id) {
      deliver(s, f, t_ns, out);
      return;
    }
  ++c_.frames_in;
  ++c_.rejected[int(hal::Reject::wrong_id)];
}

void Node::deliver(Slot& slot, const hal::CanFrame& f, int64_t t_ns, Sink& out) {
  ++c_.frames_in;
  hal::CanFrame o;
  // Receive time in us for TimeSource::receive channels (kernel SO_TIMESTAMPNS live, the log's
  // time in replay); others ignore it.
  const hal::ChannelEvent ev = slot.ch->on_frame(f, uint64_t(t_ns < 0 ? 0 : t_ns / 1000), o);
  c_.lost += ev.lost;
  if (ev.reject != hal::Reject::none) {
    ++c_.rejected[int(ev.reject)];
    return;
  }
  switch (ev.kind) {
    case hal::SampleKind::none: ++c_.primed; break;
    case hal::SampleKind::hold: ++c_.held; break;
    case hal::SampleKind::sample:
      ++c_.filtered;
      if (ev.filter_rejected) ++c_.filter_refused;
      break;
  }
  slot.last_valid_ns = t_ns;
  if (slot.stale_ns > 0) slot.next_stale_ns = t_ns + slot.stale_ns;
  if (ev.published) {
    ++c_.frames_out;
    out.emit(o, t_ns);
  }
}

int64_t Node::next_deadline_ns() const {
  int64_t d = next_status_ns_;
  for (const Slot& s : ch_)
    if (s.next_stale_ns < d) d = s.next_stale_ns;
  return d;
}

void Node::on_tick(int64_t now_ns, Sink& out) {
  if (now_ns > latest_ns_) latest_ns_ = now_ns;
  for (Slot& s : ch_) {
    if (s.stale_ns <= 0 || now_ns < s.next_stale_ns) continue;
    hal::CanFrame o;
    s.ch->stale(o);
    ++c_.stale;
    ++c_.frames_out;
    out.emit(o, now_ns);
    // Once per timeout while it lasts; after a long pause, not one per missed period.
    s.next_stale_ns += s.stale_ns;
    if (s.next_stale_ns <= now_ns) s.next_stale_ns = now_ns + s.stale_ns;
  }
  if (now_ns >= next_status_ns_) {
    send_status(now_ns, out);
    next_status_ns_ += int64_t(cfg_.status_period_ms) * 1000000;
    if (next_status_ns_ <= now_ns)
      next_status_ns_ = now_ns + int64_t(cfg_.status_period_ms) * 1000000;
  }
}

namespace {

// Each row's one name: its own key, or (key nullptr) the name of the status counter it sends.
// The rejected_<reason> rows are not here: the reasons' table names them (reject_reasons).
using T = CounterTable;
constexpr uint8_t no_counter = 0xFF;
struct RowName {
  T::Row row;
  const char* key;  // nullptr: to_string(counter)
  uint8_t counter;  // a hal::StatusCounter, or no_counter
};
constexpr RowName row_names[] = {
    {T::frames_in, nullptr, uint8_t(hal::StatusCounter::frames_in)},
    {T::filtered, "filtered", no_counter},
    {T::primed, "primed", no_counter},
    {T::held, "held", no_counter},
    {T::rejected, "rejected", no_counter},
    {T::filter_refused, "filter_refused", no_counter},
    {T::filter_rejected, nullptr, uint8_t(hal::StatusCounter::filter_rejected)},
    {T::lost, nullptr, uint8_t(hal::StatusCounter::lost)},
    {T::bus_errors, nullptr, uint8_t(hal::StatusCounter::bus_errors)},
    {T::frames_out, nullptr, uint8_t(hal::StatusCounter::frames_out)},
    {T::stale, nullptr, uint8_t(hal::StatusCounter::stale)},
    {T::saturated, nullptr, uint8_t(hal::StatusCounter::saturated)},
    {T::status, "status", no_counter},
    {T::rx_overflow, nullptr, uint8_t(hal::StatusCounter::rx_overflow)},
    {T::tx_dropped, nullptr, uint8_t(hal::StatusCounter::tx_dropped)},
    {T::reloads, "reloads", no_counter},
    {T::reload_refused, "reload_refused", no_counter},
    {T::uptime_s, nullptr, uint8_t(hal::StatusCounter::uptime_s)},
    {T::balanced, "balanced", no_counter},
};

constexpr bool is_reason_row(T::Row r) {
  return r >= T::rejected_first && r < T::rejected_first + hal::reject_reason_count - 1;
}
constexpr const hal::RejectReason& reason_of(T::Row r) {
  return hal::reject_reasons[r - T::rejected_first];
}

// Each row named once (row_names in Row order, the reasons' rows aside), and each status counter
// sent from exactly one row.
constexpr bool rows_named_in_order() {
  size_t i = 0;
  for (uint8_t r = 0; r < T::row_count; ++r) {
    if (is_reason_row(T::Row(r))) continue;
    if (i >= std::size(row_names) || row_names[i].row != r) return false;
    ++i;
  }
  return i == std::size(row_names);
}
static_assert(rows_named_in_order(), "row_names: one row each, in CounterTable::Row's order");
constexpr bool every_status_counter_has_one_row() {
  for (uint8_t k = 0; k < hal::status_counter_count; ++k) {
    int n = 0;
    for (const RowName& r : row_names) n += r.counter == k ? 1 : 0;
    for (const hal::RejectReason& r : hal::reject_reasons) n += uint8_t(r.counter) == k ? 1 : 0;
    if (n != 1) return false;
  }
  return true;
}
static_assert(every_status_counter_has_one_row(), "every status counter is one row's");

constexpr const RowName* name_of(T::Row r) {
  for (const RowName& n : row_names)
    if (n.row == r) return &n;
  return nullptr;
}

}  // namespace

const char* CounterTable::key(Row r) {
  if (is_reason_row(r)) return hal::to_string(reason_of(r).counter);  // "rejected_crc"
  const RowName* n = name_of(r);
  if (n == nullptr) return "?";
  return n->key != nullptr ? n->key : hal::to_string(hal::StatusCounter(n->counter));
}

CounterTable::Row CounterTable::row_of(hal::StatusCounter c) {
  if (const hal::Reject r = hal::reject_counted_by(c); r != hal::Reject::none)
    return rejected_row(r);
  for (const RowName& n : row_names)
    if (n.counter == uint8_t(c)) return n.row;
  return balanced;  // not reached: every status counter has its row (static_assert above)
}

CounterTable Node::counter_table(int64_t now_ns) const {
  CounterTable t;
  uint64_t* v = t.values;
  v[T::frames_in] = c_.frames_in;
  v[T::filtered] = c_.filtered;
  v[T::primed] = c_.primed;
  v[T::held] = c_.held;
  v[T::rejected] = c_.rejected_total();
  for (const hal::RejectReason& r : hal::reject_reasons)
    v[T::rejected_row(r.value)] = c_.rejected[uint8_t(r.value)];
  v[T::filter_refused] = c_.filter_refused;
  v[T::filter_rejected] = c_.held + c_.filter_refused;
  v[T::lost] = c_.lost;
  v[T::bus_errors] = c_.bus_errors;
  v[T::frames_out] = c_.frames_out;
  v[T::stale] = c_.stale;
  for (const Slot& s : ch_) v[T::saturated] += s.ch->counters().saturated;
  v[T::status] = c_.status;
  v[T::rx_overflow] = ext_ ? ext_->rx_overflow : 0;
  v[T::tx_dropped] = ext_ ? ext_->tx_dropped : 0;
  v[T::reloads] = c_.reloads;
  v[T::reload_refused] = c_.reload_refused;
  v[T::uptime_s] = now_ns > start_ns_ ? uint64_t((now_ns - start_ns_) / 1000000000) : 0;
  v[T::balanced] = c_.balanced() ? 1 : 0;
  return t;
}

void Node::send_status(int64_t now_ns, Sink& out) {
  const CounterTable t = counter_table(now_ns);  // the counts as they were when the burst began
  for (uint8_t i = 0; i < hal::status_counter_count; ++i) {
    hal::StatusMsg m;
    m.counter = hal::StatusCounter(i);
    m.channel = hal::status_channel_node;
    // The wire value wraps; consumers take differences.
    m.value = uint32_t(t[CounterTable::row_of(m.counter)] & 0xFFFFFFFFu);
    m.alive = status_alive_++;
    out.emit(hal::encode(cfg_.status_id, m), now_ns);
    ++c_.status;
  }
}

std::string Node::summary() const {
  const CounterTable t = counter_table();
  // "key value": every count by its one name.
  const auto kv = [&](T::Row r) { return std::string(T::key(r)) + " " + std::to_string(t[r]); };
  std::string s = kv(T::frames_in) + " = " + kv(T::filtered) + " + " + kv(T::primed) + " + " +
                  kv(T::held) + " + " + kv(T::rejected) +
                  (t[T::balanced] ? "" : "  (UNBALANCED: a bug)") + "\n";
  s += "rejected by reason:";  // each reason by its name, the suffix of its row's key
  for (const hal::RejectReason& r : hal::reject_reasons)
    s += std::string(" ") + r.key + " " + std::to_string(t[T::rejected_row(r.value)]);
  s += "\n";
  s += kv(T::lost) + " (alive-counter gaps), " + kv(T::rx_overflow) + " (kernel drops), " +
       kv(T::bus_errors) + "\n";
  s += kv(T::frames_out) + " (" + kv(T::stale) + ", " + kv(T::saturated) + "), " + kv(T::status) +
       ", " + kv(T::tx_dropped) + "; " + kv(T::filter_refused) + "\n";
  if (t[T::reloads] != 0 || t[T::reload_refused] != 0)
    s += kv(T::reloads) + ", " + kv(T::reload_refused) + " (SIGHUP)\n";
  for (size_t i = 0; i < ch_.size(); ++i) {
    const hal::ChannelCounters k = ch_[i].ch->counters();
    appendf(s,
            "channel %s (%s -> %s): accepted %u, rejected %u, lost %u, frames_out %u, value %.6g, "
            "derivative %.6g\n",
            cfg_.channels[i].name.c_str(), hal::frame_id_text(ch_[i].input).c_str(),
            hal::frame_id_text(ch_[i].ch->output_id()).c_str(), k.decode.accepted,
            k.decode.rejected_total(), k.decode.lost, k.frames_out, owners_[i]->value(),
            owners_[i]->derivative());
    if (const ChannelTuning a = tuning(i); a.is_auto)
      appendf(s, "channel %s: F = auto: F %.9g, alpha %.9g, switches %u\n",
              cfg_.channels[i].name.c_str(), a.F, a.alpha, a.switches);
  }
  return s;
}

ChannelTuning Node::tuning(size_t i) const { return owners_[i]->tuning(); }

void Node::continue_from(const Node& before, int64_t now_ns) {
  c_ = before.c_;
  ++c_.reloads;
  start_ns_ = before.start_ns_;
  latest_ns_ = now_ns > before.latest_ns_ ? now_ns : before.latest_ns_;
  status_alive_ = before.status_alive_;
  next_status_ns_ =
      cfg_.status_period_ms > 0 ? now_ns + int64_t(cfg_.status_period_ms) * 1000000 : INT64_MAX;
}

void Node::status_line(char* out, size_t size) const {
  // The main counts, each by its one name (formatted in place: no allocation on the loop).
  static constexpr T::Row shown[] = {
      T::frames_in,   T::filtered,   T::primed,     T::held,       T::rejected, T::lost,
      T::rx_overflow, T::frames_out, T::tx_dropped, T::bus_errors, T::reloads,  T::reload_refused};
  const CounterTable t = counter_table();
  size_t n = 0;
  if (size != 0) out[0] = '\0';
  for (T::Row r : shown) {
    if (n >= size) break;
    const int w =
        snprintf(out + n, size - n, "%s%s %llu", n ? " " : "", T::key(r), (unsigned long long)t[r]);
    if (w < 0) break;
    n += size_t(w);
  }
  // F = auto channels: the live tuning, "; NAME F 123.4 alpha 4 switches 2".
  for (size_t i = 0; i < ch_.size() && n < size; ++i) {
    const ChannelTuning a = owners_[i]->tuning();
    if (!a.is_auto) continue;
    const int w = snprintf(out + n, size - n, "; %s F %.6g alpha %.6g switches %u",
                           cfg_.channels[i].name.c_str(), a.F, a.alpha, a.switches);
    if (w < 0) break;
    n += size_t(w);
  }
}

std::string Node::stats() const {
  std::string s;
  const CounterTable t = counter_table();
  for (uint8_t r = 0; r < T::row_count; ++r)
    appendf(s, "%s %llu\n", T::key(T::Row(r)), (unsigned long long)t[T::Row(r)]);
  // F = auto channels: "channel.NAME.F 123.4" (%.17g: the F itself), .alpha, .switches.
  for (size_t i = 0; i < ch_.size(); ++i) {
    const ChannelTuning a = owners_[i]->tuning();
    if (!a.is_auto) continue;
    const char* n = cfg_.channels[i].name.c_str();
    appendf(s, "channel.%s.F %.17g\nchannel.%s.alpha %.17g\nchannel.%s.switches %u\n", n, a.F, n,
            a.alpha, n, a.switches);
  }
  return s;
}

}  // namespace qsmf::node
