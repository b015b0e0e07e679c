// The host libraries: qsmf::hal_host's candump writer and reader round trip one frame.
#include <stdio.h>

#include <qsmf/hal/host/candump_log.hpp>
#include <qsmf/hal/linux/socketcan.hpp>
#include <sstream>

int main() {
  std::ostringstream text;
  qsmf::hal::LogWriter w(text);
  qsmf::hal::CanFrame f{};
  f.id = 0x123;
  f.len = 2;
  f.data[0] = 0xDE;
  f.data[1] = 0xAD;
  w.write(1700000000, 5, "vcan0", f);
  std::istringstream in(text.str());
  qsmf::hal::LogReader r(in);
  qsmf::hal::LogRecord rec;
  const bool ok = r.next(rec) && rec.frame.id == 0x123 && rec.frame.len == 2 &&
                  rec.frame.data[1] == 0xAD && rec.interface == "vcan0";
  // The SocketCAN backend links (this kernel may have no CAN: opening is not the point here).
  printf("candump %s: %s", ok ? "ok" : "FAILED", text.str().c_str());
  printf("socketcan link state: %s\n",
         qsmf::hal::socketcan::to_string(qsmf::hal::socketcan::LinkState::up));
  return ok ? 0 : 1;
}
