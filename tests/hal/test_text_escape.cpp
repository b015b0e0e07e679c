// qsmf/hal/host/text_escape.hpp: which bytes a text value may not hold, and how messages show
// untrusted text. The expected strings are written out by hand from the rules in the header
// (UTF-8 validity as RFC 3629 defines it: no overlong forms, no surrogates, nothing past U+10FFFF).
#include <gtest/gtest.h>

#include <string>

#include "qsmf/hal/host/text_escape.hpp"

namespace {

using qsmf::hal::escape_text;
using qsmf::hal::find_control_byte;
using qsmf::hal::is_control_byte;

std::string bytes(const char* s, size_t n) { return std::string(s, n); }

TEST(TextEscape, ControlBytesAreC0ButTabAndDel) {
  for (int c = 0; c < 256; ++c) {
    const bool want = (c < 0x20 && c != '\t') || c == 0x7F;
    EXPECT_EQ(is_control_byte(static_cast<unsigned char>(c)), want) << c;
  }
  EXPECT_EQ(find_control_byte("abc"), std::string::npos);
  EXPECT_EQ(find_control_byte("a\tb"), std::string::npos);
  EXPECT_EQ(find_control_byte(bytes("2\0003", 3)), 1u);
  EXPECT_EQ(find_control_byte("12\r"), 2u);
  EXPECT_EQ(find_control_byte("\x7f\x01"), 0u);
  EXPECT_EQ(find_control_byte("caf\xc3\xa9"), std::string::npos);  // UTF-8 is not control
}

TEST(TextEscape, PrintableAsciiAndUtf8StayAsTheyAre) {
  EXPECT_EQ(escape_text("F = 200 # [channel a]"), "F = 200 # [channel a]");
  EXPECT_EQ(escape_text("caf\xc3\xa9"), "caf\xc3\xa9");            // U+00E9
  EXPECT_EQ(escape_text("\xc2\xa0"), "\xc2\xa0");                  // U+00A0, first kept
  EXPECT_EQ(escape_text("\xd9\xa1"), "\xd9\xa1");                  // U+0661 (a digit)
  EXPECT_EQ(escape_text("\xe2\x82\xac"), "\xe2\x82\xac");          // U+20AC
  EXPECT_EQ(escape_text("\xf0\x9f\x98\x80"), "\xf0\x9f\x98\x80");  // U+1F600
  EXPECT_EQ(escape_text("\xf4\x8f\xbf\xbf"), "\xf4\x8f\xbf\xbf");  // U+10FFFF
}

TEST(TextEscape, ControlBytesBackslashAndBrokenUtf8AreEscaped) {
  EXPECT_EQ(escape_text(bytes("2\0003", 3)), "2\\x003");
  EXPECT_EQ(escape_text("\t\r\n\x1b[31m\x7f"), "\\x09\\x0d\\x0a\\x1b[31m\\x7f");
  EXPECT_EQ(escape_text("C:\\x00"), "C:\\\\x00");  // a typed backslash is not an escape
  EXPECT_EQ(escape_text("\xc2\x80\xc2\x9f"), "\\xc2\\x80\\xc2\\x9f");  // C1 controls
  EXPECT_EQ(escape_text("\xff\xfe"), "\\xff\\xfe");
  EXPECT_EQ(escape_text("\x80"), "\\x80");                             // stray continuation
  EXPECT_EQ(escape_text("\xc0\xaf"), "\\xc0\\xaf");                    // overlong '/'
  EXPECT_EQ(escape_text("\xe0\x80\xaf"), "\\xe0\\x80\\xaf");           // overlong '/'
  EXPECT_EQ(escape_text("\xed\xa0\x80"), "\\xed\\xa0\\x80");           // surrogate U+D800
  EXPECT_EQ(escape_text("\xf4\x90\x80\x80"), "\\xf4\\x90\\x80\\x80");  // U+110000
  EXPECT_EQ(escape_text("\xe2\x82"), "\\xe2\\x82");                    // cut short at the end
  EXPECT_EQ(escape_text("\xe2\x82x"), "\\xe2\\x82x");                  // cut short by ASCII
  EXPECT_EQ(escape_text("\xc3\xa9\xc3"), "\xc3\xa9\\xc3");
  EXPECT_EQ(qsmf::hal::escape_byte(0), "\\x00");
  EXPECT_EQ(qsmf::hal::escape_byte(0xAB), "\\xab");
}

}  // namespace
