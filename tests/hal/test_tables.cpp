// The name tables of the HAL (reject.hpp, protocol.hpp's status counters, error_class.hpp) and
// frame_id_text(): every row where it belongs, every name once, the names that must agree do.
#include <gtest/gtest.h>
#include <stdio.h>

#include <set>
#include <string>

#include "qsmf/hal/error_class.hpp"
#include "qsmf/hal/frame_id_text.hpp"
#include "qsmf/hal/reject.hpp"

namespace {

using namespace qsmf::hal;

TEST(Tables, EveryRejectReasonHasOneRowAndItsOwnStatusCounter) {
  std::set<std::string> keys, counters;
  for (uint8_t i = 1; i < reject_reason_count; ++i) {
    const RejectReason& r = reject_reason(Reject(i));
    EXPECT_EQ(r.value, Reject(i));
    keys.insert(r.key);
    counters.insert(to_string(r.counter));
    // The summary's word and the --stats key / status counter name are one name.
    EXPECT_EQ(std::string("rejected_") + r.key, to_string(r.counter));
    EXPECT_EQ(reject_counted_by(r.counter), r.value);
    EXPECT_STREQ(to_string(r.value), r.text);
  }
  EXPECT_EQ(keys.size(), size_t(reject_reason_count - 1));
  EXPECT_EQ(counters.size(), size_t(reject_reason_count - 1));
  EXPECT_STREQ(to_string(Reject::none), "accepted");
  EXPECT_STREQ(to_string(Reject(reject_reason_count)), "unknown reject reason");
}

TEST(Tables, OnlyTheRejectedCountersCountAReason) {
  size_t counting = 0;
  for (uint8_t i = 0; i < status_counter_count; ++i) {
    const StatusCounter c = StatusCounter(i);
    const bool rejected = std::string(to_string(c)).rfind("rejected_", 0) == 0;
    EXPECT_EQ(reject_counted_by(c) != Reject::none, rejected) << to_string(c);
    counting += rejected;
  }
  EXPECT_EQ(counting, size_t(reject_reason_count - 1));
}

TEST(Tables, StatusCounterNamesAreUniqueAndInOrder) {
  std::set<std::string> names;
  for (uint8_t i = 0; i < status_counter_count; ++i) {
    EXPECT_EQ(uint8_t(status_counter_names[i].value), i);
    names.insert(to_string(StatusCounter(i)));
  }
  EXPECT_EQ(names.size(), size_t(status_counter_count));
  EXPECT_STREQ(to_string(StatusCounter::uptime_s), "uptime_s");
  EXPECT_STREQ(to_string(StatusCounter(status_counter_count)), "unknown");
}

TEST(Tables, ErrorClassesAreTheTenBitsWithTheirOwnNames) {
  std::set<std::string> names;
  uint32_t all = 0;
  for (const ErrorClass& c : error_classes) {
    names.insert(c.name);
    all |= c.bit;
  }
  EXPECT_EQ(names.size(), size_t(error_class_count));
  EXPECT_EQ(all, 0x3FFu);  // CAN_ERR_TX_TIMEOUT .. CAN_ERR_CNT
  EXPECT_STREQ(error_classes[6].name, "bus-off");
}

// Against printf's formatting of the same identifiers, including ones beyond their format.
TEST(Tables, FrameIdTextIsPrintfsHexWithTheFormatsDigitCount) {
  const uint32_t ids[] = {0,          1,          0x7F,        0x100,     0x7FF,
                          0x800,      0xFFF,      0x1000,      0x12345,   0x1ABCDEF0,
                          0x1FFFFFFF, 0x20000000, 0xFFFFFFFFu, 0xDEADBEEF};
  for (const uint32_t id : ids)
    for (const bool ext : {false, true}) {
      char want[16];
      snprintf(want, sizeof want, ext ? "0x%08X" : "0x%03X", unsigned(id));
      EXPECT_STREQ(frame_id_text(FrameId{id, ext}).c_str(), want);
    }
  static_assert(frame_id_text(FrameId{0x100, false}).text[4] == '0');
}

}  // namespace
