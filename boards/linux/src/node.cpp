// qsmf-node's logic: routing, counting, status frames, stale outputs. See node.hpp.
#include "node.hpp"

#include <stdio.h>

#include "qsmf/hal/encode.hpp"
#include "qsmf/q.hpp"

namespace qsmf::node {

struct ChannelHolder {
  virtual ~ChannelHolder() = default;
  virtual hal::ChannelInterface& get() = 0;
  virtual const char* setup_error() const = 0;
  virtual double value() const = 0;  // the concrete Channel's (not virtual in hal: see channel.hpp)
  virtual double derivative() const = 0;
};

namespace {

template <class C> struct HolderOf final : ChannelHolder {
  C ch;
  explicit HolderOf(const typename C::Config& c) : ch(c) {}
  hal::ChannelInterface& get() override { return ch; }
  const char* setup_error() const override { return ch.setup_error(); }
  double value() const override { return ch.value(); }
  double derivative() const override { return ch.derivative(); }
};

hal::TimeSource time_of(const ChannelConfig& c) {
  if (!c.from_timestamps) return hal::TimeSource::nominal;
  return c.receive_timestamps ? hal::TimeSource::receive : hal::TimeSource::sensor;
}

// The fields every sensor's channel takes alike from its ChannelConfig; then the holder.
template <class Ch>
std::unique_ptr<ChannelHolder> hold(typename Ch::Config k, const ChannelConfig& c) {
  k.decoder.id = c.input;
  k.codec.T = c.T;
  k.codec.time = time_of(c);
  k.out = c.output;
  k.params = {c.F, c.alpha, c.T};
  k.start_at_first_sample = c.start_at_first_sample;
  return std::make_unique<HolderOf<Ch>>(k);
}

template <class V> std::unique_ptr<ChannelHolder> make_encoder(const ChannelConfig& c) {
  using Ch = hal::Channel<hal::EncoderCodec<V>>;
  typename Ch::Config k;
  k.decoder.max_abs_delta = c.max_abs_delta;
  k.codec.counts_per_rev = c.counts_per_rev;
  k.codec.unit = c.unit;
  k.codec.mode = c.mode;
  return hold<Ch>(k, c);
}

template <class V> std::unique_ptr<ChannelHolder> make_ultrasonic(const ChannelConfig& c) {
  using Ch = hal::Channel<hal::UltrasonicCodec<V>>;
  typename Ch::Config k;
  k.decoder.max_echo_us = c.max_echo_us;
  k.codec.temperature_c = c.temperature_c;
  k.codec.max_range_cm = c.max_range_cm;
  k.codec.no_echo = c.no_echo;
  return hold<Ch>(k, c);
}

std::unique_ptr<ChannelHolder> make_channel(const ChannelConfig& c) {
  const bool enc = c.sensor == Sensor::encoder;
  switch (c.policy) {
    case Policy::f32: return enc ? make_encoder<float>(c) : make_ultrasonic<float>(c);
    case Policy::f64: return enc ? make_encoder<double>(c) : make_ultrasonic<double>(c);
    case Policy::fixed: return enc ? make_encoder<q16_16>(c) : make_ultrasonic<q16_16>(c);
  }
  return nullptr;
}

const char* reject_key(int r) {
  switch (hal::Reject(r)) {
    case hal::Reject::wrong_id: return "id";
    case hal::Reject::wrong_format: return "format";
    case hal::Reject::wrong_length: return "length";
    case hal::Reject::bad_crc: return "crc";
    case hal::Reject::repeated: return "repeated";
    case hal::Reject::out_of_range: return "range";
    case hal::Reject::none: break;
  }
  return "none";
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
  // Outputs defaulted from the protocol (no output_id) may collide: check the resolved ones.
  for (size_t i = 0; i < n->ch_.size(); ++i) {
    const hal::FrameId oi = n->ch_[i].ch->output_id();
    const ChannelConfig& ci = cfg.channels[i];
    auto clash = [&](const std::string& what) {
      error = filename + ":" + std::to_string(ci.line) + ": [channel " + ci.name + "]: output " +
              format_frame_id(oi) + " " + what + " (set output_id)";
      return nullptr;
    };
    if (oi == cfg.status_id) return clash("is the node's status_id");
    for (size_t j = 0; j < n->ch_.size(); ++j) {
      if (n->ch_[j].input == oi)
        return clash("is channel '" + cfg.channels[j].name + "''s input_id");
      if (j < i && n->ch_[j].ch->output_id() == oi)
        return clash("is also channel '" + cfg.channels[j].name + "''s output");
    }
  }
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
  next_status_ns_ =
      cfg_.status_period_ms > 0 ? now_ns + int64_t(cfg_.status_period_ms) * 1000000 : INT64_MAX;
  for (Slot& s : ch_) {
    s.last_valid_ns = now_ns;
    s.next_stale_ns = s.stale_ns > 0 ? now_ns + s.stale_ns : INT64_MAX;
  }
}

void Node::on_frame(const hal::CanFrame& f, int64_t t_ns, Sink& out) {
  if (f.error) {  // its id holds error classes, not an identifier: never routed to a channel
    ++c_.bus_errors;
    return;
  }
  ++c_.in;
  Slot* slot = nullptr;
  for (Slot& s : ch_)
    if (s.input.id == f.id && s.input.extended == f.extended) {
      slot = &s;
      break;
    }
  if (slot == nullptr)  // same number, other format: the decoder says wrong_format
    for (Slot& s : ch_)
      if (s.input.id == f.id) {
        slot = &s;
        break;
      }
  if (slot == nullptr) {
    ++c_.rejected[int(hal::Reject::wrong_id)];
    return;
  }
  hal::CanFrame o;
  // Receive time in us for TimeSource::receive channels (kernel SO_TIMESTAMPNS live, the log's
  // time in replay); others ignore it.
  const hal::ChannelEvent ev = slot->ch->on_frame(f, uint64_t(t_ns < 0 ? 0 : t_ns / 1000), o);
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
  slot->last_valid_ns = t_ns;
  if (slot->stale_ns > 0) slot->next_stale_ns = t_ns + slot->stale_ns;
  if (ev.published) {
    ++c_.outputs;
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
  for (Slot& s : ch_) {
    if (s.stale_ns <= 0 || now_ns < s.next_stale_ns) continue;
    hal::CanFrame o;
    s.ch->stale(o);
    ++c_.stale;
    ++c_.outputs;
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

uint32_t Node::status_value(hal::StatusCounter k, int64_t now_ns) const {
  using K = hal::StatusCounter;
  using R = hal::Reject;
  uint64_t v = 0;
  switch (k) {
    case K::frames_in: v = c_.in; break;
    case K::frames_out: v = c_.outputs; break;
    case K::rejected_id: v = c_.rejected[int(R::wrong_id)]; break;
    case K::rejected_format: v = c_.rejected[int(R::wrong_format)]; break;
    case K::rejected_length: v = c_.rejected[int(R::wrong_length)]; break;
    case K::rejected_crc: v = c_.rejected[int(R::bad_crc)]; break;
    case K::rejected_repeated: v = c_.rejected[int(R::repeated)]; break;
    case K::rejected_range: v = c_.rejected[int(R::out_of_range)]; break;
    case K::lost: v = c_.lost; break;
    case K::bus_errors: v = c_.bus_errors; break;
    case K::rx_overflow: v = ext_ ? ext_->rx_overflow : 0; break;
    case K::tx_dropped: v = ext_ ? ext_->tx_dropped : 0; break;
    case K::filter_rejected: v = c_.held + c_.filter_refused; break;
    case K::saturated:
      for (const Slot& s : ch_) v += s.ch->counters().saturated;
      break;
    case K::stale: v = c_.stale; break;
    case K::uptime_s: v = uint64_t((now_ns - start_ns_) / 1000000000); break;
  }
  return uint32_t(v & 0xFFFFFFFFu);  // the wire value wraps; consumers take differences
}

void Node::send_status(int64_t now_ns, Sink& out) {
  for (uint8_t i = 0; i < hal::status_counter_count; ++i) {
    hal::StatusMsg m;
    m.counter = hal::StatusCounter(i);
    m.channel = hal::status_channel_node;
    m.value = status_value(m.counter, now_ns);
    m.alive = status_alive_++;
    out.emit(hal::encode(cfg_.status_id, m), now_ns);
    ++c_.status;
  }
}

std::string Node::summary() const {
  std::string s;
  const NodeCounters& c = c_;
  appendf(s, "frames in %llu = filtered %llu + primed %llu + held %llu + rejected %llu%s\n",
          (unsigned long long)c.in, (unsigned long long)c.filtered, (unsigned long long)c.primed,
          (unsigned long long)c.held, (unsigned long long)c.rejected_total(),
          c.balanced() ? "" : "  (UNBALANCED: a bug)");
  s += "rejected by reason:";
  for (int r = 1; r < hal::reject_reason_count; ++r)
    appendf(s, " %s %llu", reject_key(r), (unsigned long long)c.rejected[r]);
  s += "\n";
  appendf(s, "lost (alive-counter gaps) %llu, kernel drops (SO_RXQ_OVFL) %llu, bus errors %llu\n",
          (unsigned long long)c.lost, (unsigned long long)(ext_ ? ext_->rx_overflow : 0),
          (unsigned long long)c.bus_errors);
  appendf(
      s,
      "frames out: outputs %llu (stale %llu), status %llu, tx dropped %llu; filter refused %llu\n",
      (unsigned long long)c.outputs, (unsigned long long)c.stale, (unsigned long long)c.status,
      (unsigned long long)(ext_ ? ext_->tx_dropped : 0), (unsigned long long)c.filter_refused);
  for (size_t i = 0; i < ch_.size(); ++i) {
    const hal::ChannelCounters k = ch_[i].ch->counters();
    appendf(s,
            "channel %s (%s -> %s): accepted %u, rejected %u, lost %u, out %u, value %.6g, "
            "derivative %.6g\n",
            cfg_.channels[i].name.c_str(), format_frame_id(ch_[i].input).c_str(),
            format_frame_id(ch_[i].ch->output_id()).c_str(), k.decode.accepted,
            k.decode.rejected_total(), k.decode.lost, k.frames_out, owners_[i]->value(),
            owners_[i]->derivative());
  }
  return s;
}

std::string Node::stats() const {
  std::string s;
  const NodeCounters& c = c_;
  auto kv = [&](const char* k, uint64_t v) { appendf(s, "%s %llu\n", k, (unsigned long long)v); };
  kv("in", c.in);
  kv("filtered", c.filtered);
  kv("primed", c.primed);
  kv("held", c.held);
  kv("rejected", c.rejected_total());
  for (int r = 1; r < hal::reject_reason_count; ++r) {
    char k[32];
    snprintf(k, sizeof k, "rejected_%s", reject_key(r));
    kv(k, c.rejected[r]);
  }
  kv("filter_refused", c.filter_refused);
  kv("lost", c.lost);
  kv("bus_errors", c.bus_errors);
  kv("outputs", c.outputs);
  kv("stale", c.stale);
  kv("status", c.status);
  kv("rx_overflow", ext_ ? ext_->rx_overflow : 0);
  kv("tx_dropped", ext_ ? ext_->tx_dropped : 0);
  kv("balanced", c.balanced() ? 1 : 0);
  return s;
}

}  // namespace qsmf::node
