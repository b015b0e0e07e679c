// qsmf-fault-tool: the traffic and fault side of the reliability tests on vcan0, written against
// the raw SocketCAN API only (linux/can.h), independent of the node's own backend, so that what
// it counts as sent is an independent measurement.
//
//   qsmf-fault-tool stream IF [--rate HZ] [--count N] [--stop-file F] [--stats FILE]
//       Valid frames, alternating EncoderRaw (0x100) and UltrasonicRaw (0x110), each with its own
//       alive counter, CRC-8 and sensor timestamp, paced at HZ frames/s (0: as fast as the
//       socket takes them). The alive counter advances only for a frame the kernel accepted, so
//       a frame the node never sees shows as a gap there. ENETDOWN (link down) and ENODEV/ENXIO
//       (interface deleted: the socket is re-created once it is back) are waited out and
//       counted, not sent. Ends after N frames, when F exists, or on SIGTERM/SIGINT.
//   qsmf-fault-tool errors IF [--each K]
//       K error frames (CAN_ERR_FLAG) of each of the 10 classes in linux/can/error.h, then K of
//       bus-off + restarted together and K of every class at once. Counts per class as
//       class_<name> (the names of qsmf/hal/error_class.hpp, as the node's bus_error_class_<name>).
//   qsmf-fault-tool flood IF [--seconds S] [--stats FILE]
//       As fast as the socket takes them: garbage on the consumed identifiers (bad CRC, wrong
//       length), frames the node's kernel filter must keep away (other identifiers, 29-bit and
//       remote frames on the consumed numbers). The garbage is counted as flood_<node's key>
//       (flood_rejected_crc, flood_rejected_length), the counter it must show up in.
// Statistics files hold "key value" lines.
#include <errno.h>
#include <fcntl.h>
#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

// The names (and the error classes' bits) come from the tables the node reports by, header-only
// and freestanding; the bits are checked against linux/can/error.h where the backend is
// compiled (hal/linux/src/socketcan.cpp). Everything else about the frames is built here.
#include "qsmf/hal/error_class.hpp"
#include "qsmf/hal/reject.hpp"

namespace {

namespace qh = qsmf::hal;

// The node's --stats key for a reason ("rejected_crc").
std::string node_key(qh::Reject r) { return qh::to_string(qh::reject_reason(r).counter); }

volatile sig_atomic_t g_stop = 0;
extern "C" void on_signal(int) { g_stop = 1; }

int64_t now_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return int64_t(ts.tv_sec) * 1000000000 + ts.tv_nsec;
}

void sleep_ns(int64_t ns) {
  if (ns <= 0) return;
  timespec ts{time_t(ns / 1000000000), long(ns % 1000000000)};
  nanosleep(&ts, nullptr);
}

bool file_exists(const std::string& p) { return !p.empty() && access(p.c_str(), F_OK) == 0; }

[[noreturn]] void die(const char* what) {
  fprintf(stderr, "qsmf-fault-tool: %s: %s\n", what, strerror(errno));
  exit(1);
}

// Opens a raw CAN socket on ifname; -1 with errno if the interface is not there.
int open_socket(const char* ifname, bool send_only, bool nonblock) {
  const unsigned idx = if_nametoindex(ifname);
  if (idx == 0) return -1;
  const int fd = socket(PF_CAN, SOCK_RAW | SOCK_CLOEXEC | (nonblock ? SOCK_NONBLOCK : 0), CAN_RAW);
  if (fd < 0) die("socket(PF_CAN)");
  if (send_only && setsockopt(fd, SOL_CAN_RAW, CAN_RAW_FILTER, nullptr, 0) != 0)
    die("CAN_RAW_FILTER");
  sockaddr_can a{};
  a.can_family = AF_CAN;
  a.can_ifindex = int(idx);
  if (bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) {
    const int e = errno;
    close(fd);
    errno = e;
    return -1;
  }
  return fd;
}

// CRC-8/AUTOSAR (poly 0x2F, init 0xFF, xorout 0xFF) over the data ID (identifier, 4 bytes LE)
// and the payload before the CRC byte: hal/PROTOCOL.md, written here independently.
uint8_t crc8(const uint8_t* p, size_t n, uint8_t c) {
  for (size_t i = 0; i < n; ++i) {
    c = uint8_t(c ^ p[i]);
    for (int b = 0; b < 8; ++b) c = uint8_t((c & 0x80) ? (c << 1) ^ 0x2F : c << 1);
  }
  return c;
}
void seal(can_frame& f) {
  const uint32_t id = f.can_id & CAN_SFF_MASK;
  const uint8_t idb[4] = {uint8_t(id), uint8_t(id >> 8), uint8_t(id >> 16), uint8_t(id >> 24)};
  f.data[f.can_dlc - 1] = uint8_t(crc8(f.data, size_t(f.can_dlc - 1), crc8(idb, 4, 0xFF)) ^ 0xFF);
}

struct Stats {
  std::vector<std::pair<std::string, uint64_t>> kv;
  void set(const std::string& k, uint64_t v) {
    for (auto& p : kv)
      if (p.first == k) {
        p.second = v;
        return;
      }
    kv.emplace_back(k, v);
  }
  void write(const std::string& path) const {
    FILE* f = path.empty() ? stdout : fopen(path.c_str(), "w");
    if (f == nullptr) die("stats file");
    for (const auto& p : kv) fprintf(f, "%s %llu\n", p.first.c_str(), (unsigned long long)p.second);
    if (f != stdout) fclose(f);
  }
};

struct Args {
  std::string ifname, stop_file, stats;
  double rate = 2000, seconds = 2;
  uint64_t count = 0, each = 3;
};

// ---- stream -------------------------------------------------------------------------------

int cmd_stream(const Args& a) {
  int fd = open_socket(a.ifname.c_str(), true, false);
  if (fd < 0) die(a.ifname.c_str());
  uint64_t sent_enc = 0, sent_ult = 0, failed_down = 0, failed_nodev = 0, enobufs = 0, reopened = 0;
  uint8_t alive_enc = 0, alive_ult = 0;
  uint32_t count = 1000;
  const int64_t t0 = now_ns();
  const int64_t period = a.rate > 0 ? int64_t(1e9 / a.rate) : 0;
  int64_t next = t0;
  uint64_t k = 0;
  bool down_waiting = false;
  while (!g_stop && (a.count == 0 || sent_enc + sent_ult < a.count) && !file_exists(a.stop_file)) {
    if (period > 0) {
      const int64_t t = now_ns();
      if (next > t) sleep_ns(next - t);
      // Sleep jitter is made up (the soak needs its rate), but a sensor samples on its own
      // clock: slots missed in an outage (link down, interface gone) are not sent late in a
      // burst. Such a burst, 256 frames per identifier before the node rebinds, would alias
      // its mod-256 alive counter and hide the gap.
      if (t - next > 10000000) next = t;
      next += period;
    }
    const bool enc = (k % 2) == 0;
    can_frame f{};
    const uint16_t ts_us = uint16_t((now_ns() - t0) / 1000);
    if (enc) {
      // A smooth velocity profile: 0 .. 40 counts per frame.
      const uint32_t c = count + uint32_t(20.0 + 20.0 * std::sin(double(sent_enc) * 1e-3));
      f.can_id = 0x100;
      f.can_dlc = 8;
      memcpy(f.data, &c, 4);  // little-endian host (x86-64), as the wire is
      f.data[4] = uint8_t(ts_us);
      f.data[5] = uint8_t(ts_us >> 8);
      f.data[6] = alive_enc;
      seal(f);
      count = c;
    } else {
      const uint16_t echo = (sent_ult % 97) == 50
                                ? uint16_t(0xFFFF)
                                : uint16_t(2900 + 400 * std::sin(double(sent_ult) * 0.01));
      f.can_id = 0x110;
      f.can_dlc = 6;
      f.data[0] = uint8_t(echo);
      f.data[1] = uint8_t(echo >> 8);
      f.data[2] = uint8_t(ts_us);
      f.data[3] = uint8_t(ts_us >> 8);
      f.data[4] = alive_ult;
      seal(f);
    }
    if (fd < 0) {  // the interface is gone: look for it again
      fd = open_socket(a.ifname.c_str(), true, false);
      if (fd < 0) {
        ++failed_nodev;
        sleep_ns(2000000);
        continue;
      }
      ++reopened;
    }
    const ssize_t n = write(fd, &f, sizeof f);
    if (n == ssize_t(sizeof f)) {
      ++k;
      down_waiting = false;
      if (enc) {
        ++sent_enc;
        alive_enc = uint8_t(alive_enc + 1);
      } else {
        ++sent_ult;
        alive_ult = uint8_t(alive_ult + 1);
      }
      continue;
    }
    const int e = errno;
    if (e == ENOBUFS || e == EAGAIN) {
      ++enobufs;
      sleep_ns(100000);
      continue;
    }
    if (e == ENETDOWN) {
      if (!down_waiting) down_waiting = true;
      ++failed_down;
      sleep_ns(2000000);
      continue;
    }
    if (e == ENODEV || e == ENXIO) {
      close(fd);
      fd = -1;
      ++failed_nodev;
      continue;
    }
    die("write");
  }
  if (fd >= 0) close(fd);
  Stats s;
  s.set("sent", sent_enc + sent_ult);
  s.set("sent_encoder", sent_enc);
  s.set("sent_ultrasonic", sent_ult);
  s.set("failed_down", failed_down);
  s.set("failed_nodev", failed_nodev);
  s.set("enobufs", enobufs);
  s.set("reopened", reopened);
  s.set("elapsed_ms", uint64_t((now_ns() - t0) / 1000000));
  s.write(a.stats);
  return 0;
}

// ---- errors -------------------------------------------------------------------------------

bool write_frame(int fd, const can_frame& f) {
  for (int tries = 0; tries < 1000; ++tries) {
    if (write(fd, &f, sizeof f) == ssize_t(sizeof f)) return true;
    if (errno != ENOBUFS && errno != EAGAIN) return false;
    sleep_ns(100000);
  }
  return false;
}

int cmd_errors(const Args& a) {
  const int fd = open_socket(a.ifname.c_str(), true, false);
  if (fd < 0) die(a.ifname.c_str());
  uint64_t per_class[qh::error_class_count] = {};
  uint64_t total = 0;
  auto send_err = [&](uint32_t classes) {
    can_frame f{};
    f.can_id = CAN_ERR_FLAG | classes;
    f.can_dlc = CAN_ERR_DLC;
    if (classes & CAN_ERR_LOSTARB) f.data[0] = 5;  // bit 5 lost
    if (classes & CAN_ERR_CRTL) f.data[1] = CAN_ERR_CRTL_RX_PASSIVE | CAN_ERR_CRTL_TX_WARNING;
    if (classes & CAN_ERR_PROT) {
      f.data[2] = CAN_ERR_PROT_STUFF;
      f.data[3] = CAN_ERR_PROT_LOC_DATA;
    }
    if (classes & CAN_ERR_TRX) f.data[4] = CAN_ERR_TRX_CANH_SHORT_TO_GND;
    if (classes & CAN_ERR_CNT) {
      f.data[6] = 128;
      f.data[7] = 127;
    }  // TX / RX error counters
    if (!write_frame(fd, f)) die("write error frame");
    for (uint8_t b = 0; b < qh::error_class_count; ++b)
      if (classes & qh::error_classes[b].bit) ++per_class[b];
    ++total;
  };
  for (const qh::ErrorClass& c : qh::error_classes)
    for (uint64_t i = 0; i < a.each; ++i) send_err(c.bit);
  for (uint64_t i = 0; i < a.each; ++i) send_err(CAN_ERR_BUSOFF | CAN_ERR_RESTARTED);
  for (uint64_t i = 0; i < a.each; ++i) send_err(0x3FFu);
  close(fd);
  Stats s;
  s.set("error_frames", total);
  for (uint8_t b = 0; b < qh::error_class_count; ++b)
    s.set(std::string("class_") + qh::error_classes[b].name, per_class[b]);
  s.write(a.stats);
  return 0;
}

// ---- flood --------------------------------------------------------------------------------

int cmd_flood(const Args& a) {
  const int fd = open_socket(a.ifname.c_str(), true, false);
  if (fd < 0) die(a.ifname.c_str());
  uint64_t consumed_bad_crc = 0, consumed_bad_len = 0, foreign = 0, enobufs = 0;
  uint32_t rnd = 12345;
  auto next_rnd = [&] {
    rnd = rnd * 1103515245u + 12345u;
    return rnd >> 8;
  };
  const int64_t end = now_ns() + int64_t(a.seconds * 1e9);
  uint64_t k = 0;
  while (!g_stop && now_ns() < end) {
    can_frame f{};
    const unsigned kind = unsigned(k % 8);
    for (auto& b : f.data) b = uint8_t(next_rnd());
    switch (kind) {
      case 0:
      case 1:
        f.can_id = 0x100;
        f.can_dlc = 8;
        break;  // consumed, CRC wrong
      case 2:
        f.can_id = 0x110;
        f.can_dlc = 6;
        break;  // consumed, CRC wrong
      case 3:
        f.can_id = 0x100;
        f.can_dlc = uint8_t(next_rnd() % 8);
        break;  // wrong length
      case 4:
        f.can_id = 0x123;
        f.can_dlc = 8;
        break;  // nobody's identifier
      case 5:
        f.can_id = CAN_EFF_FLAG | 0x100;
        f.can_dlc = 8;
        break;  // 29-bit, same number
      case 6:
        f.can_id = CAN_RTR_FLAG | 0x100;
        f.can_dlc = 0;
        break;  // remote frame
      default:
        f.can_id = 0x7FF;
        f.can_dlc = 8;
        break;
    }
    // A random byte is right by chance once in 256: seal those wrong on purpose.
    if (kind <= 2) {
      can_frame g = f;
      seal(g);
      if (g.data[f.can_dlc - 1] == f.data[f.can_dlc - 1]) f.data[f.can_dlc - 1] ^= 1;
    }
    if (write(fd, &f, sizeof f) != ssize_t(sizeof f)) {
      if (errno == ENOBUFS || errno == EAGAIN) {
        ++enobufs;
        sleep_ns(20000);
        continue;
      }
      die("write");
    }
    ++k;
    if (kind <= 2)
      ++consumed_bad_crc;
    else if (kind == 3)
      ++consumed_bad_len;
    else
      ++foreign;
  }
  close(fd);
  Stats s;
  s.set("flood_consumed", consumed_bad_crc + consumed_bad_len);
  s.set("flood_" + node_key(qh::Reject::bad_crc), consumed_bad_crc);
  s.set("flood_" + node_key(qh::Reject::wrong_length), consumed_bad_len);
  s.set("flood_foreign", foreign);
  s.set("flood_enobufs", enobufs);
  s.write(a.stats);
  return 0;
}

[[noreturn]] void usage() {
  fprintf(
      stderr,
      "usage: qsmf-fault-tool stream|errors|flood IFACE [--rate HZ] [--count N] [--stop-file F]\n"
      "       [--stats FILE] [--each K] [--seconds S]\n");
  exit(2);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) usage();
  const std::string cmd = argv[1];
  Args a;
  a.ifname = argv[2];
  for (int i = 3; i < argc; ++i) {
    const std::string k = argv[i];
    if (i + 1 >= argc) usage();
    const char* v = argv[++i];
    if (k == "--rate")
      a.rate = atof(v);
    else if (k == "--count")
      a.count = strtoull(v, nullptr, 10);
    else if (k == "--stop-file")
      a.stop_file = v;
    else if (k == "--stats")
      a.stats = v;
    else if (k == "--each")
      a.each = strtoull(v, nullptr, 10);
    else if (k == "--seconds")
      a.seconds = atof(v);
    else
      usage();
  }
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigaction(SIGTERM, &sa, nullptr);
  sigaction(SIGINT, &sa, nullptr);
  if (cmd == "stream") return cmd_stream(a);
  if (cmd == "errors") return cmd_errors(a);
  if (cmd == "flood") return cmd_flood(a);
  usage();
}
