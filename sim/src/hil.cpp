#include "qsmf/sim/hil.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <qsmf/hal/decode.hpp>
#include <qsmf/hal/encode.hpp>
#include <qsmf/hal/frame_id_text.hpp>
#include <qsmf/hal/host/candump_log.hpp>
#include <qsmf/hal/linux/socketcan.hpp>
#include <qsmf/hal/messages.hpp>
#include <qsmf/hal/protocol.hpp>
#include <qsmf/hal/scale.hpp>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "qsmf/sim/text.hpp"

namespace qsmf::sim {

namespace {

std::string g17(double x) { return fmt(x, 17); }

int64_t now_ns(clockid_t c) {
  timespec ts{};
  clock_gettime(c, &ts);
  return int64_t(ts.tv_sec) * 1000000000 + ts.tv_nsec;
}

std::string slurp(const std::string& path) {
  std::ifstream f(path);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

// Starts a program with stdout/stderr into `log`; returns its pid.
pid_t spawn(const std::vector<std::string>& argv, const std::string& log) {
  std::vector<char*> a;
  for (const auto& s : argv) a.push_back(const_cast<char*>(s.c_str()));
  a.push_back(nullptr);
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error(std::string("fork: ") + std::strerror(errno));
  if (pid == 0) {
    const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) {
      dup2(fd, 1);
      dup2(fd, 2);
      close(fd);
    }
    execv(a[0], a.data());
    std::fprintf(stderr, "exec %s: %s\n", a[0], std::strerror(errno));
    _exit(127);
  }
  return pid;
}

int wait_exit(pid_t pid) {
  int st = 0;
  while (waitpid(pid, &st, 0) < 0 && errno == EINTR) {}
  return WIFEXITED(st) ? WEXITSTATUS(st) : 128 + (WIFSIGNALED(st) ? WTERMSIG(st) : 0);
}

void check_node(const std::string& node) {
  if (access(node.c_str(), X_OK) != 0)
    throw std::runtime_error(
        node + ": qsmf-node not found or not executable (build it, or give --node PATH)");
}

// The node's output frames, in arrival order, each placed at the sample it answers: one output per
// sample, and an alive-counter gap moves the place past the samples whose outputs were lost.
// on(sample, frame index, message) for each good frame.
struct OutputWalk {
  size_t bad = 0;   // frames that did not decode
  size_t lost = 0;  // outputs missing by alive-counter gaps
  size_t end = 0;   // the place after the last output
};
template <class On>
OutputWalk walk_outputs(const std::vector<hal::CanFrame>& out, hal::FrameId id, On&& on) {
  OutputWalk walk;
  hal::OutputDecoder dec(id);
  for (size_t i = 0; i < out.size(); ++i) {
    const auto d = dec.decode(out[i]);
    if (!d.ok()) {
      ++walk.bad;
      continue;
    }
    walk.end += d.lost;
    walk.lost += d.lost;
    on(walk.end, i, d.msg);
    ++walk.end;
  }
  return walk;
}

}  // namespace

WireSetup wire_setup(const Scenario& s, const ScenarioResult& r) {
  WireSetup w;
  std::string ch;
  hal::OutputKind kind{};
  if (s.sensor == SensorKind::ultrasonic) {
    w.input_id = hal::default_ultrasonic_id;
    w.output_id = hal::default_ultrasonic_out_id;
    kind = hal::OutputKind::ultrasonic;
    // The missing echoes read as the sensor does, or held where the headline qsmf holds them
    // (the tuner's advice: they are its "no reading" value).
    const char* no_echo = !r.held.empty()            ? "no-sample"
                          : s.no_echo == NoEcho::max ? "max-range"
                                                     : "zero";
    ch = "sensor = ultrasonic\ntemperature = " + g17(s.temperature_c) + "\nno_echo = " + no_echo +
         "\nmax_range_cm = " + g17(s.range_max) + "\nmax_echo_us = 65534\n";
  } else if (s.sensor == SensorKind::encoder) {
    const bool vel = s.encoder_output == EncoderOutput::velocity;
    w.input_id = hal::default_encoder_id;
    w.output_id = vel ? hal::default_encoder_velocity_out_id : hal::default_encoder_angle_out_id;
    kind = vel ? hal::OutputKind::encoder_velocity : hal::OutputKind::encoder_angle;
    ch = "sensor = encoder\nmode = " + std::string(vel ? "velocity" : "angle") +
         "\ncounts_per_rev = " + std::to_string(s.counts_per_rev) +
         "\nunit = deg\nmax_abs_delta = 2147483647\n";
  } else {
    throw std::invalid_argument(s.name +
                                ": HIL needs a scenario with sensor = ultrasonic or encoder "
                                "(the node only takes sensor frames)");
  }
  const hal::OutputScale os = hal::output_scale(kind);
  w.value_lsb = os.value_lsb;
  w.derivative_lsb = os.derivative_lsb;
  w.node_config = "# written by qsmf-sim --hil for scenario " + s.name +
                  "\n[node]\nstatus_period_ms = 0\n\n"
                  "[channel " +
                  s.name + "]\n" + ch + "input_id = " + hal::frame_id_text(w.input_id).c_str() +
                  "\noutput_id = " + hal::frame_id_text(w.output_id).c_str() + "\nF = " + g17(r.F) +
                  "\nalpha = " + g17(r.alpha) + "\nT = " + g17(s.T) +
                  "\npolicy = double\nstart_at_first_sample = no\nstale_timeout_ms = 0\n";
  return w;
}

std::vector<hal::CanFrame> sensor_frames(const Trace& tr, const WireSetup& w) {
  std::vector<hal::CanFrame> out;
  out.reserve(tr.raw.size());
  for (size_t i = 0; i < tr.raw.size(); ++i) {
    const uint16_t ts = uint16_t(uint64_t(std::llround(double(i) * tr.T * 1e6)) & 0xFFFFu);
    if (tr.raw_kind == RawKind::ultrasonic_echo_us) {
      hal::UltrasonicMsg m;
      m.echo_us = uint16_t(tr.raw[i]);
      m.timestamp_us = ts;
      m.alive = uint8_t(i & 0xFFu);
      out.push_back(hal::encode(w.input_id, m));
    } else if (tr.raw_kind == RawKind::encoder_count) {
      hal::EncoderMsg m;
      m.count = tr.raw[i];
      m.timestamp_us = ts;
      m.alive = uint8_t(i & 0xFFu);
      out.push_back(hal::encode(w.input_id, m));
    } else {
      throw std::invalid_argument("trace has no sensor frames");
    }
  }
  return out;
}

WireRun offline_wire(const ScenarioResult& r, const WireSetup& w) {
  const FilterResult* q = r.find("qsmf");
  if (!q) throw std::logic_error("no qsmf run");
  WireRun o;
  o.expected = q->run.y.size();
  const auto vs = hal::output_scale_for<double>(1.0 / w.value_lsb);
  const auto ds = hal::output_scale_for<double>(1.0 / w.derivative_lsb);
  for (size_t k = 0; k < o.expected; ++k) {
    bool sat = false;
    o.y.push_back(double(vs.to_int(q->run.y[k], hal::i24_min, hal::i24_max, sat)) * w.value_lsb);
    o.dy.push_back(double(ds.to_int(q->run.dy[k], hal::i24_min, hal::i24_max, sat)) *
                   w.derivative_lsb);
    o.status.push_back(sat ? hal::out_status::saturated : 0);
  }
  o.received = o.expected;
  return o;
}

WireRun decode_outputs(const std::vector<hal::CanFrame>& out, const WireSetup& w, size_t expected) {
  WireRun o;
  o.expected = expected;
  o.y.assign(expected, std::nan(""));
  o.dy.assign(expected, std::nan(""));
  o.status.assign(expected, 0);
  const OutputWalk walk =
      walk_outputs(out, w.output_id, [&](size_t k, size_t, const hal::OutputMsg& m) {
        ++o.received;
        if (k >= expected) return;
        o.y[k] = double(m.value) * w.value_lsb;
        o.dy[k] = double(m.derivative) * w.derivative_lsb;
        o.status[k] = m.status;
        if (m.status & hal::out_status::rejected) ++o.rejected_frames;
      });
  o.bad = walk.bad;
  o.lost = walk.lost;
  // Outputs missing at the end (no later frame revealed the gap) are lost too.
  if (walk.end < expected) o.lost += expected - walk.end;
  return o;
}

WireRun run_replay(const std::string& node, const std::vector<hal::CanFrame>& frames,
                   const WireSetup& w, double T, size_t expected, const std::string& dir) {
  check_node(node);
  std::filesystem::create_directories(dir);
  const std::string cfg = dir + "/node.conf", in = dir + "/sensor.log", out = dir + "/node-out.log",
                    stats = dir + "/node.stats", log = dir + "/node.stderr";
  std::ofstream(cfg) << w.node_config;
  {
    std::ofstream f(in);
    hal::LogWriter lw(f);
    for (size_t i = 0; i < frames.size(); ++i) {
      const uint64_t ns = uint64_t(std::llround((1.0 + double(i) * T) * 1e9));
      uint64_t s = 0;
      uint32_t us = 0;
      hal::LogWriter::split_ns(ns, s, us);
      if (!lw.write(s, us, "vcan0", frames[i]))
        throw std::runtime_error(in + ": cannot write the sensor log");
    }
  }
  const int rc = wait_exit(spawn({node, "--config", cfg, "--replay", in, "--write", out,
                                  "--no-status", "--quiet", "--stats", stats},
                                 log));
  if (rc != 0)
    throw std::runtime_error("qsmf-node --replay failed (exit " + std::to_string(rc) +
                             "): " + slurp(log));
  std::ifstream f(out);
  hal::LogReader rd(f);
  hal::LogRecord rec;
  std::vector<hal::CanFrame> got;
  while (rd.next(rec))
    if (rec.frame.id == w.output_id.id && rec.frame.extended == w.output_id.extended)
      got.push_back(rec.frame);
  if (!rd.error().ok()) throw std::runtime_error(out + ": " + rd.describe_error());
  WireRun o = decode_outputs(got, w, expected);
  o.node_stats = slurp(stats);
  return o;
}

WireRun run_live(const std::vector<hal::CanFrame>& frames, const WireSetup& w, double T,
                 size_t expected, const LiveOptions& opt) {
  check_node(opt.node);
  std::filesystem::create_directories(opt.work_dir);
  const std::string cfg = opt.work_dir + "/node.conf", ready = opt.work_dir + "/node.ready",
                    stats = opt.work_dir + "/node.stats", log = opt.work_dir + "/node.stderr";
  std::ofstream(cfg) << w.node_config;
  std::filesystem::remove(ready);
  std::filesystem::remove(stats);

  // The listener first, so no output can be missed.
  std::string err;
  hal::socketcan::Options rxo;
  rxo.interface = opt.interface;
  rxo.consume = {w.output_id};
  rxo.error_frames = false;
  rxo.rcvbuf_bytes = 4 << 20;
  auto rx = hal::socketcan::Bus::open(rxo, err);
  if (!rx) throw std::runtime_error(err);
  hal::socketcan::Options txo;
  txo.interface = opt.interface;
  txo.error_frames = false;
  auto tx = hal::socketcan::Bus::open(txo, err);
  if (!tx) throw std::runtime_error(err);

  const pid_t node = spawn({opt.node, "--config", cfg, "--interface", opt.interface, "--no-status",
                            "--quiet", "--ready", ready, "--stats", stats, "--rcvbuf", "4194304"},
                           log);
  for (int i = 0;; ++i) {
    std::error_code ec;
    if (std::filesystem::exists(ready, ec) && std::filesystem::file_size(ready, ec) > 0) break;
    int st = 0;
    if (waitpid(node, &st, WNOHANG) == node)
      throw std::runtime_error("qsmf-node exited before it was ready: " + slurp(log));
    if (i > 1000) {
      kill(node, SIGKILL);
      wait_exit(node);
      throw std::runtime_error("qsmf-node not ready after 10 s: " + slurp(log));
    }
    usleep(10000);
  }

  struct Got {
    hal::CanFrame f;
    int64_t ns;
  };
  std::vector<Got> got;
  got.reserve(expected + 16);
  std::atomic<bool> stop{false};
  std::atomic<size_t> n_got{0};
  std::thread listener([&] {
    hal::socketcan::Received r;
    while (!stop.load()) {
      const auto wres = rx->receive(r, 20);
      if (wres == hal::socketcan::Wait::frame) {
        got.push_back({r.frame, r.kernel_ns});
        n_got.store(got.size());
      } else if (wres == hal::socketcan::Wait::failed || wres == hal::socketcan::Wait::shutdown) {
        break;
      }
    }
  });

  std::vector<int64_t> sent_ns(frames.size(), 0);
  const int64_t period = int64_t(std::llround(T / opt.speed * 1e9));
  const int64_t t0 = now_ns(CLOCK_MONOTONIC) + 20000000;
  size_t tx_fail = 0;
  for (size_t i = 0; i < frames.size(); ++i) {
    const int64_t due = t0 + int64_t(i) * period;
    timespec ts{time_t(due / 1000000000), long(due % 1000000000)};
    while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {}
    sent_ns[i] = now_ns(CLOCK_REALTIME);
    if (!tx->send(frames[i])) ++tx_fail;
    if (!opt.quiet && i % 1000 == 999)
      std::fprintf(stderr, "  hil: %zu/%zu frames sent, %zu outputs back\r", i + 1, frames.size(),
                   n_got.load());
  }
  // Wait for the tail: until every output is in, or 2 s without progress.
  size_t last = n_got.load();
  for (int quiet_ms = 0; n_got.load() < expected && quiet_ms < 2000; quiet_ms += 10) {
    usleep(10000);
    if (n_got.load() != last) {
      last = n_got.load();
      quiet_ms = 0;
    }
  }
  stop.store(true);
  rx->wake();
  listener.join();
  kill(node, SIGTERM);
  const int rc = wait_exit(node);
  if (!opt.quiet) std::fprintf(stderr, "\n");

  std::vector<hal::CanFrame> frames_out;
  for (const Got& g : got) frames_out.push_back(g.f);
  WireRun o = decode_outputs(frames_out, w, expected);
  o.node_stats = slurp(stats);
  if (rc != 0) o.node_stats += "qsmf-node exit status " + std::to_string(rc) + ": " + slurp(log);
  if (tx_fail) o.node_stats += "frames the sim could not send: " + std::to_string(tx_fail) + "\n";
  // Latency of each output against the send time of the input frame that caused it, placed as
  // decode_outputs places it.
  const size_t lead = frames.size() - expected;
  const double late_ns = opt.late_factor * double(period);
  walk_outputs(frames_out, w.output_id, [&](size_t k, size_t i, const hal::OutputMsg&) {
    if (k >= expected || got[i].ns <= 0) return;
    const double lat = double(got[i].ns - sent_ns[k + lead]);
    o.latency_us.push_back(lat / 1e3);
    if (lat > late_ns) ++o.late;
  });
  return o;
}

HilComparison compare(const ScenarioResult& r, const WireRun& ref, const WireRun& got) {
  HilComparison c;
  const Trace& tr = r.trace;
  c.offline = score(ref.y, ref.dy, tr.truth, tr.truth_d, r.windows);
  c.hil = score(got.y, got.dy, tr.truth, tr.truth_d, r.windows);
  bool first = true;
  for (size_t k = 0; k < ref.y.size(); ++k) {
    const bool same = k < got.y.size() && got.y[k] == ref.y[k] && got.dy[k] == ref.dy[k];
    if (!same) {
      if (first) {
        c.first_mismatch = k;
        first = false;
      }
      ++c.mismatches;
    }
  }
  return c;
}

}  // namespace qsmf::sim
