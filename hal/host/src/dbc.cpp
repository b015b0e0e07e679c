// DBC reader and writer: see dbc.hpp for what is read, skipped, parsed-but-unusable and refused.
#include "qsmf/hal/host/dbc.hpp"

#include <errno.h>
#include <string.h>

#include <charconv>
#include <fstream>
#include <sstream>
#include <system_error>

#include "qsmf/hal/host/number_text.hpp"
#include "qsmf/hal/host/text_escape.hpp"

namespace qsmf::hal {

const DbcSignalDef* DbcMessage::find(std::string_view signal) const {
  for (const DbcSignalDef& s : signals)
    if (s.name == signal) return &s;
  return nullptr;
}

const DbcMessage* Dbc::find(std::string_view message) const {
  for (const DbcMessage& m : messages)
    if (m.name == message) return &m;
  return nullptr;
}

const DbcMessage* Dbc::find(FrameId id) const {
  for (const DbcMessage& m : messages)
    if (m.id == id) return &m;
  return nullptr;
}

namespace {

// Vector's pseudo-message that holds signals assigned to no message (CANdb++ writes it).
constexpr uint64_t independent_signals_id = 0xC0000000u;
constexpr uint64_t dbc_extended_bit = 0x80000000u;

// ---- tokens --------------------------------------------------------------------------------

enum class Tok : uint8_t { end, ident, number, string, punct };

struct Token {
  Tok kind = Tok::end;
  std::string_view text;  // strings: between the quotes, escapes not yet undone
  size_t line = 0;
  size_t col = 0;           // 0-based column of its first character
  bool line_start = false;  // the first token on its line
};

bool is_ident_start(char c) { return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || c == '_'; }
bool is_digit(char c) { return c >= '0' && c <= '9'; }
bool is_ident_char(char c) { return is_ident_start(c) || is_digit(c); }

std::string show(std::string_view s) {  // for messages: printable, bounded
  std::string o;
  for (char c : s.substr(0, 40)) o += (c >= 0x20 && c < 0x7F) ? c : '?';
  if (s.size() > 40) o += "...";
  return o;
}

std::string unescape(std::string_view s) {
  std::string o;
  o.reserve(s.size());
  for (size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '\\' && i + 1 < s.size()) ++i;
    o += s[i];
  }
  return o;
}

bool tokenize(std::string_view s, const std::string& file, std::vector<Token>& out,
              std::string& error) {
  size_t i = 0, line = 1, line_begin = 0;
  bool at_line_start = true;
  if (s.substr(0, 3) == "\xEF\xBB\xBF") i = 3;  // a UTF-8 byte-order mark, as some editors write
  auto fail = [&](size_t at_line, const std::string& what) {
    error = file + ":" + std::to_string(at_line) + ": " + what;
    return false;
  };
  while (i < s.size()) {
    const char c = s[i];
    if (c == '\n') {
      ++line;
      at_line_start = true;
      line_begin = ++i;
      continue;
    }
    if (c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v') {
      ++i;
      continue;
    }
    Token t;
    t.line = line;
    t.col = i - line_begin;
    t.line_start = at_line_start;
    at_line_start = false;
    const size_t b = i;
    if (c == '"') {
      ++i;
      while (i < s.size() && s[i] != '"') {
        if (s[i] == '\\' && i + 1 < s.size()) ++i;
        if (s[i] == '\n') {
          ++line;
          line_begin = i + 1;
        }
        ++i;
      }
      if (i >= s.size())
        return fail(t.line, "string not closed by '\"' before the end of the file");
      t.kind = Tok::string;
      t.text = s.substr(b + 1, i - b - 1);
      ++i;
    } else if (is_ident_start(c)) {
      while (i < s.size() && is_ident_char(s[i])) ++i;
      t.kind = Tok::ident;
      t.text = s.substr(b, i - b);
    } else if (is_digit(c) || ((c == '-' || c == '+' || c == '.') && i + 1 < s.size() &&
                               (is_digit(s[i + 1]) || (s[i + 1] == '.' && c != '.' &&
                                                       i + 2 < s.size() && is_digit(s[i + 2]))))) {
      if (c == '-' || c == '+') ++i;
      while (i < s.size() && is_digit(s[i])) ++i;
      if (i < s.size() && s[i] == '.') {
        ++i;
        while (i < s.size() && is_digit(s[i])) ++i;
      }
      if (i < s.size() && (s[i] == 'e' || s[i] == 'E')) {
        size_t j = i + 1;
        if (j < s.size() && (s[j] == '+' || s[j] == '-')) ++j;
        if (j < s.size() && is_digit(s[j])) {
          i = j;
          while (i < s.size() && is_digit(s[i])) ++i;
        }
      }
      if (i < s.size() && (is_ident_char(s[i]) || s[i] == '.'))
        return fail(line, "malformed number '" + show(s.substr(b, i + 1 - b)) + "'");
      t.kind = Tok::number;
      t.text = s.substr(b, i - b);
    } else if (c == ':' || c == ';' || c == ',' || c == '|' || c == '@' || c == '(' || c == ')' ||
               c == '[' || c == ']' || c == '+' || c == '-') {
      t.kind = Tok::punct;
      t.text = s.substr(b, 1);
      ++i;
    } else {
      const unsigned char u = static_cast<unsigned char>(c);
      if (u >= 0x80)
        return fail(line,
                    "a byte >= 0x80 outside a string (only comments and names in quotes may use "
                    "another encoding)");
      char buf[48];
      snprintf(buf, sizeof buf,
               u < 0x20 || u == 0x7F ? "unexpected control character 0x%02X"
                                     : "unexpected character '%c'",
               u);
      return fail(line, buf);
    }
    out.push_back(t);
  }
  Token e;  // the end, reported on the last line that holds something
  e.line = out.empty() ? line : out.back().line;
  out.push_back(e);
  return true;
}

// Every keyword that can start a statement: BU_ ends its node list at one, and a statement that
// is skipped up to its ';' must not run into one that starts a line.
bool is_keyword(std::string_view k) {
  static const char* const keywords[] = {"VERSION",
                                         "NS_",
                                         "BS_",
                                         "BU_",
                                         "BO_",
                                         "SG_",
                                         "EV_",
                                         "ENVVAR_DATA_",
                                         "EV_DATA_",
                                         "CM_",
                                         "BA_DEF_",
                                         "BA_DEF_DEF_",
                                         "BA_",
                                         "BA_DEF_REL_",
                                         "BA_REL_",
                                         "BA_DEF_DEF_REL_",
                                         "BA_DEF_SGTYPE_",
                                         "BA_SGTYPE_",
                                         "VAL_",
                                         "VAL_TABLE_",
                                         "SIG_VALTYPE_",
                                         "SIGTYPE_VALTYPE_",
                                         "SIG_GROUP_",
                                         "SG_MUL_VAL_",
                                         "BO_TX_BU_",
                                         "SGTYPE_",
                                         "SGTYPE_VAL_",
                                         "SIG_TYPE_REF_",
                                         "CAT_DEF_",
                                         "CAT_",
                                         "FILTER",
                                         "BU_SG_REL_",
                                         "BU_EV_REL_",
                                         "BU_BO_REL_"};
  for (const char* w : keywords)
    if (k == w) return true;
  return false;
}

// Statements read only up to their ';' (they change no signal's bits).
bool is_skipped(std::string_view k) {
  static const char* const skipped[] = {"CM_",
                                        "VAL_TABLE_",
                                        "VAL_",
                                        "BO_TX_BU_",
                                        "EV_",
                                        "ENVVAR_DATA_",
                                        "EV_DATA_",
                                        "SIG_GROUP_",
                                        "SIGTYPE_VALTYPE_",
                                        "SGTYPE_",
                                        "SGTYPE_VAL_",
                                        "SIG_TYPE_REF_",
                                        "CAT_DEF_",
                                        "CAT_",
                                        "FILTER",
                                        "BU_SG_REL_",
                                        "BU_EV_REL_",
                                        "BU_BO_REL_",
                                        "BA_DEF_REL_",
                                        "BA_REL_",
                                        "BA_DEF_DEF_REL_",
                                        "BA_DEF_SGTYPE_",
                                        "BA_SGTYPE_"};
  for (const char* w : skipped)
    if (k == w) return true;
  return false;
}

// ---- parser --------------------------------------------------------------------------------

struct FrameFormatValue {  // one BA_ "VFrameFormat" BO_ id value;
  FrameId id{};
  bool by_index = false;
  uint64_t index = 0;
  std::string name;
  size_t line = 0;
};

struct Parser {
  Parser(const std::vector<Token>& tokens, const std::string& f, std::string& e, Dbc& d)
      : t(tokens), file(f), error(e), dbc(d) {}
  const std::vector<Token>& t;
  const std::string& file;
  std::string& error;
  Dbc& dbc;
  size_t k = 0;
  // VFrameFormat: the enum list (BA_DEF_), the default (BA_DEF_DEF_), per message (BA_).
  std::vector<std::string> ff_enum;
  bool ff_defined = false;
  size_t ff_def_line = 0;
  bool ff_default_set = false;
  FrameFormatValue ff_default;
  std::vector<FrameFormatValue> ff_values;

  const Token& peek(size_t ahead = 0) const {
    return t[k + ahead < t.size() ? k + ahead : t.size() - 1];
  }
  const Token& next() {
    const Token& x = t[k];
    if (k + 1 < t.size()) ++k;
    return x;
  }
  bool fail(size_t line, const std::string& what) {
    error = file + ":" + std::to_string(line) + ": " + what;
    return false;
  }
  static std::string describe(const Token& x) {
    switch (x.kind) {
      case Tok::end: return "the end of the file";
      case Tok::string: return "a string";
      default: return "'" + show(x.text) + "'";
    }
  }
  bool expect_punct(char c, const char* in) {
    const Token& x = peek();
    if (x.kind != Tok::punct || x.text[0] != c)
      return fail(x.line, std::string(in) + ": expected '" + c + "', got " + describe(x));
    next();
    return true;
  }
  bool accept_punct(char c) {
    if (peek().kind == Tok::punct && peek().text[0] == c) {
      next();
      return true;
    }
    return false;
  }
  bool expect_ident(const char* in, const char* what, std::string_view& out) {
    const Token& x = peek();
    if (x.kind != Tok::ident)
      return fail(x.line, std::string(in) + ": expected " + what + ", got " + describe(x));
    out = next().text;
    return true;
  }
  bool expect_string(const char* in, const char* what, std::string& out) {
    const Token& x = peek();
    if (x.kind != Tok::string)
      return fail(x.line,
                  std::string(in) + ": expected " + what + " in quotes, got " + describe(x));
    out = unescape(next().text);
    return true;
  }
  bool expect_uint(const char* in, const char* what, uint64_t max, uint64_t& out) {
    const Token& x = peek();
    uint64_t v = 0;
    bool ok = x.kind == Tok::number && !x.text.empty() && is_digit(x.text[0]);
    if (ok) {
      const auto r = std::from_chars(x.text.data(), x.text.data() + x.text.size(), v, 10);
      ok = r.ec == std::errc() && r.ptr == x.text.data() + x.text.size();
      if (r.ec == std::errc::result_out_of_range || (ok && v > max))
        return fail(x.line, std::string(in) + ": " + what + " " + show(x.text) + " is above " +
                                std::to_string(max));
    }
    if (!ok)
      return fail(x.line, std::string(in) + ": expected " + what + " (an unsigned integer), got " +
                              describe(x));
    out = v;
    next();
    return true;
  }
  bool expect_double(const char* in, const char* what, double& out) {
    const Token& x = peek();
    if (x.kind != Tok::number)
      return fail(x.line,
                  std::string(in) + ": expected " + what + " (a number), got " + describe(x));
    const char* b = x.text.data();
    const char* e = b + x.text.size();
    if (*b == '+') ++b;  // from_chars refuses a leading '+'
    double v = 0;
    const auto r = read_double_text(b, e, v);
    if (r.ec == std::errc::result_out_of_range)
      return fail(x.line, std::string(in) + ": " + what + " " + show(x.text) +
                              " is out of the range of a double");
    if (r.ec != std::errc() || r.ptr != e)
      return fail(x.line,
                  std::string(in) + ": " + what + " '" + show(x.text) + "' is not a number");
    out = v;
    next();
    return true;
  }
  // Skips a statement up to and including its ';'. A keyword that starts a line before it means
  // the ';' is missing: refused, rather than swallowing the next statement.
  bool skip_statement(const Token& kw) {
    while (true) {
      const Token& x = peek();
      if (x.kind == Tok::end)
        return fail(kw.line, std::string(kw.text) +
                                 " statement not ended by ';' before the end of the file");
      if (x.kind == Tok::ident && x.line_start && is_keyword(x.text))
        return fail(kw.line, std::string(kw.text) + " statement not ended by ';' before the " +
                                 std::string(x.text) + " on line " + std::to_string(x.line));
      next();
      if (x.kind == Tok::punct && x.text[0] == ';') return true;
    }
  }
  bool end_statement(const char* in) { return expect_punct(';', in); }

  DbcMessage* message_by_dbc_id(uint64_t raw) {
    for (DbcMessage& m : dbc.messages) {
      const uint64_t mine = m.id.extended ? (m.id.id | dbc_extended_bit) : m.id.id;
      if (mine == raw) return &m;
    }
    return nullptr;
  }

  bool parse();
  bool parse_ns();
  bool parse_bs();
  bool parse_bu();
  bool parse_bo();
  bool parse_sg(DbcMessage* m);
  bool parse_sig_valtype();
  bool parse_ba_def(const Token& kw);
  bool parse_ba_def_def(const Token& kw);
  bool parse_ba(const Token& kw);
  bool parse_sg_mul_val(const Token& kw);
  bool finish();
};

bool Parser::parse() {
  while (peek().kind != Tok::end) {
    const Token& kw = peek();
    if (kw.kind != Tok::ident)
      return fail(
          kw.line,
          "expected a DBC keyword (BO_, SG_, CM_, BA_, ...) at the start of a statement, got " +
              describe(kw));
    const std::string_view w = kw.text;
    if (w == "VERSION") {
      next();
      std::string v;
      if (!expect_string("VERSION", "the version", v)) return false;
    } else if (w == "NS_") {
      if (!parse_ns()) return false;
    } else if (w == "BS_") {
      if (!parse_bs()) return false;
    } else if (w == "BU_") {
      if (!parse_bu()) return false;
    } else if (w == "BO_") {
      if (!parse_bo()) return false;
    } else if (w == "SG_") {
      return fail(
          kw.line,
          "SG_ outside a message: a signal must follow its BO_ line (or another SG_ of it)");
    } else if (w == "SIG_VALTYPE_") {
      if (!parse_sig_valtype()) return false;
    } else if (w == "BA_DEF_") {
      if (!parse_ba_def(next())) return false;
    } else if (w == "BA_DEF_DEF_") {
      if (!parse_ba_def_def(next())) return false;
    } else if (w == "BA_") {
      if (!parse_ba(next())) return false;
    } else if (w == "SG_MUL_VAL_") {
      if (!parse_sg_mul_val(next())) return false;
    } else if (is_skipped(w)) {
      if (!skip_statement(next())) return false;
    } else {
      return fail(kw.line, "unknown DBC keyword '" + show(w) + "'");
    }
  }
  return finish();
}

// NS_ : then the new-symbol names, one per indented line (or on the NS_ line itself).
bool Parser::parse_ns() {
  const Token& kw = next();
  if (!expect_punct(':', "NS_")) return false;
  // (BS_, BU_ and BO_ are never NS_ entries: a file indented throughout still ends the list.)
  while (peek().kind == Tok::ident && (peek().line == kw.line || peek().col > 0) &&
         peek().text != "BS_" && peek().text != "BU_" && peek().text != "BO_")
    next();
  return true;
}

// BS_: [baudrate : BTR1 , BTR2]
bool Parser::parse_bs() {
  next();
  if (!expect_punct(':', "BS_")) return false;
  if (peek().kind == Tok::number) {
    uint64_t v = 0;
    if (!expect_uint("BS_", "the baud rate", UINT32_MAX, v) || !expect_punct(':', "BS_") ||
        !expect_uint("BS_", "BTR1", UINT32_MAX, v) || !expect_punct(',', "BS_") ||
        !expect_uint("BS_", "BTR2", UINT32_MAX, v))
      return false;
  }
  return true;
}

bool Parser::parse_bu() {
  next();
  if (!expect_punct(':', "BU_")) return false;
  while (peek().kind == Tok::ident && !is_keyword(peek().text)) dbc.nodes.emplace_back(next().text);
  return true;
}

bool Parser::parse_bo() {
  const Token& kw = next();
  uint64_t raw = 0, size = 0;
  std::string_view name, tx;
  if (!expect_uint("BO_", "the message identifier", UINT32_MAX, raw)) return false;
  if (!expect_ident("BO_", "the message name", name)) return false;
  if (!expect_punct(':', "BO_")) return false;
  if (!expect_uint("BO_", "the message length in bytes", 64, size)) return false;
  if (peek().kind == Tok::ident && peek().line_start && is_keyword(peek().text))
    return fail(kw.line, "BO_ " + std::string(name) +
                             ": the transmitting node is missing (write Vector__XXX for none)");
  if (!expect_ident("BO_", "the transmitting node (Vector__XXX for none)", tx)) return false;
  if (raw == independent_signals_id) {  // signals of no message: read and dropped
    while (peek().kind == Tok::ident && peek().text == "SG_")
      if (!parse_sg(nullptr)) return false;
    return true;
  }
  DbcMessage m;
  m.name = std::string(name);
  m.line = kw.line;
  m.len = uint8_t(size);
  m.transmitter = tx == "Vector__XXX" ? "" : std::string(tx);
  if ((raw & dbc_extended_bit) != 0) {
    const uint64_t id = raw & ~dbc_extended_bit;
    if (id > eff_mask)
      return fail(kw.line, "BO_ " + m.name + ": identifier " + std::to_string(raw) +
                               " has bit 31 set (29-bit) but " + std::to_string(id) +
                               " is above 0x1FFFFFFF");
    m.id = {uint32_t(id), true};
  } else {
    if (raw > sff_mask)
      return fail(kw.line, "BO_ " + m.name + ": identifier " + std::to_string(raw) +
                               " is above 0x7FF for an 11-bit identifier (a 29-bit one is written "
                               "with bit 31 set: 2147483648 + id)");
    m.id = {uint32_t(raw), false};
  }
  for (const DbcMessage& o : dbc.messages) {
    if (o.name == m.name)
      return fail(kw.line, "BO_ " + m.name +
                               ": a message of this name is already defined at line " +
                               std::to_string(o.line));
    if (o.id == m.id)
      return fail(kw.line, "BO_ " + m.name + ": identifier " + std::to_string(raw) +
                               " is already message " + o.name + " (line " +
                               std::to_string(o.line) + ")");
  }
  dbc.messages.push_back(std::move(m));
  while (peek().kind == Tok::ident && peek().text == "SG_")
    if (!parse_sg(&dbc.messages.back())) return false;
  return true;
}

// SG_ name [M | mN | mNM] : start|length@order sign (factor,offset) [min|max] "unit" receivers
bool Parser::parse_sg(DbcMessage* m) {
  const Token& kw = next();
  DbcSignalDef d;
  d.line = kw.line;
  std::string_view name;
  if (!expect_ident("SG_", "the signal name", name)) return false;
  d.name = std::string(name);
  const std::string in_s = "SG_ " + d.name;
  const char* in = in_s.c_str();
  DbcSignal& s = d.signal;
  bool extended_mux = false;
  if (peek().kind == Tok::ident) {
    const std::string_view x = next().text;
    if (x == "M") {
      s.mux = MuxRole::multiplexor;
    } else if (x.size() >= 2 && x[0] == 'm' && is_digit(x[1])) {
      size_t e = 1;
      while (e < x.size() && is_digit(x[e])) ++e;
      uint64_t v = 0;
      const auto r = std::from_chars(x.data() + 1, x.data() + e, v, 10);
      if (r.ec != std::errc() || v > UINT32_MAX)
        return fail(kw.line, in_s + ": multiplexer value in '" + show(x) + "' is above 4294967295");
      if (e == x.size() - 1 && x[e] == 'M')
        extended_mux = true;
      else if (e != x.size())
        return fail(kw.line,
                    in_s + ": '" + show(x) + "' is not a multiplexer indicator (M, mN or mNM)");
      s.mux = MuxRole::multiplexed;
      s.mux_value = uint32_t(v);
    } else {
      return fail(kw.line,
                  in_s + ": '" + show(x) + "' is not a multiplexer indicator (M, mN or mNM)");
    }
  }
  uint64_t start = 0, length = 0, order = 0;
  if (!expect_punct(':', in)) return false;
  if (!expect_uint(in, "the start bit", 511, start) || !expect_punct('|', in)) return false;
  if (!expect_uint(in, "the length in bits", 64, length) || !expect_punct('@', in)) return false;
  if (length == 0) return fail(kw.line, in_s + ": length 0 (a signal has 1 to 64 bits)");
  if (!expect_uint(in, "the byte order (0 Motorola, 1 Intel)", 1, order)) return false;
  if (peek().kind != Tok::punct || (peek().text[0] != '+' && peek().text[0] != '-'))
    return fail(peek().line,
                in_s + ": expected '+' (unsigned) or '-' (signed) after the byte order, got " +
                    describe(peek()));
  s.is_signed = next().text[0] == '-';
  s.start_bit = uint16_t(start);
  s.length = uint8_t(length);
  s.order = order == 1 ? ByteOrder::intel : ByteOrder::motorola;
  if (!expect_punct('(', in) || !expect_double(in, "the factor", s.factor) ||
      !expect_punct(',', in) || !expect_double(in, "the offset", s.offset) ||
      !expect_punct(')', in))
    return false;
  if (!expect_punct('[', in) || !expect_double(in, "the minimum", s.min) ||
      !expect_punct('|', in) || !expect_double(in, "the maximum", s.max) || !expect_punct(']', in))
    return false;
  const size_t unit_line = peek().line;
  if (!expect_string(in, "the unit", d.unit)) return false;
  // A signal is one line (its receivers end at the line's end), so its unit may not break it;
  // nor may any other control byte, which no tool that reads the file back would show. Comments
  // (CM_) end at their ';' and may span lines.
  for (const char c : d.unit) {
    const unsigned char u = static_cast<unsigned char>(c);
    if (u < 0x20 || u == 0x7F) {
      char buf[16];
      snprintf(buf, sizeof buf, "0x%02X", u);
      return fail(unit_line, in_s + ": the unit string holds " +
                                 (c == '\n' || c == '\r' ? std::string("a line break (") + buf +
                                                               "); a signal's line ends at it"
                                                         : std::string("the control byte ") + buf) +
                                 " (only comments may hold line breaks)");
    }
  }
  // Receivers: names on this line, or continued after a comma.
  size_t last_line = t[k - 1].line;
  bool after_comma = false;
  while (true) {
    const Token& x = peek();
    if (x.kind == Tok::ident && (x.line == last_line || after_comma) &&
        !(x.line_start && is_keyword(x.text))) {
      if (x.text != "Vector__XXX") d.receivers.emplace_back(x.text);
      last_line = x.line;
      after_comma = false;
      next();
    } else if (x.kind == Tok::punct && x.text[0] == ',' && x.line == last_line) {
      after_comma = true;
      next();
    } else {
      break;
    }
  }
  if (after_comma) return fail(peek().line, in_s + ": a receiver name must follow ','");
  if (m == nullptr) return true;
  for (const DbcSignalDef& o : m->signals)
    if (o.name == d.name)
      return fail(kw.line, in_s + ": message " + m->name +
                               " already has a signal of this name (line " +
                               std::to_string(o.line) + ")");
  if (extended_mux && m->unsupported.empty()) {
    m->unsupported = "extended multiplexing (signal " + d.name +
                     " is both multiplexed and a multiplexor, 'mNM')";
    m->unsupported_line = kw.line;
  }
  m->signals.push_back(std::move(d));
  return true;
}

// SIG_VALTYPE_ id name : 0|1|2 ;
bool Parser::parse_sig_valtype() {
  const Token& kw = next();
  uint64_t raw = 0, type = 0;
  std::string_view name;
  if (!expect_uint("SIG_VALTYPE_", "the message identifier", UINT32_MAX, raw)) return false;
  if (!expect_ident("SIG_VALTYPE_", "the signal name", name)) return false;
  accept_punct(':');
  if (!expect_uint("SIG_VALTYPE_", "the value type (0 integer, 1 float, 2 double)", 2, type))
    return false;
  if (!end_statement("SIG_VALTYPE_")) return false;
  if (raw == independent_signals_id) return true;
  DbcMessage* m = message_by_dbc_id(raw);
  if (m == nullptr)
    return fail(kw.line, "SIG_VALTYPE_ for message identifier " + std::to_string(raw) +
                             ", which no BO_ defines");
  for (DbcSignalDef& d : m->signals) {
    if (d.name != name) continue;
    d.signal.type = SignalType(type);
    const unsigned want = type == 1 ? 32u : 64u;
    if (type != 0 && d.signal.length != want)
      return fail(kw.line, "SIG_VALTYPE_ " + std::string(name) + ": an IEEE " +
                               (type == 1 ? "float" : "double") + " signal has " +
                               std::to_string(want) + " bits, this one " +
                               std::to_string(d.signal.length) + " (line " +
                               std::to_string(d.line) + ")");
    return true;
  }
  return fail(kw.line, "SIG_VALTYPE_: message " + m->name + " has no signal '" + show(name) + "'");
}

// BA_DEF_ [BU_|BO_|SG_|EV_] "name" type ... ;  Only BO_ "VFrameFormat" ENUM is read.
bool Parser::parse_ba_def(const Token& kw) {
  bool bo = false;
  if (peek().kind == Tok::ident) {
    const std::string_view o = peek().text;
    if (o != "BU_" && o != "BO_" && o != "SG_" && o != "EV_")
      return fail(peek().line,
                  "BA_DEF_: expected BU_, BO_, SG_, EV_ or the attribute name in quotes, got " +
                      describe(peek()));
    bo = o == "BO_";
    next();
  }
  std::string name;
  if (!expect_string("BA_DEF_", "the attribute name", name)) return false;
  if (!(bo && name == "VFrameFormat")) return skip_statement(kw);
  if (ff_defined)
    return fail(kw.line, "BA_DEF_ \"VFrameFormat\" defined a second time (first at line " +
                             std::to_string(ff_def_line) + ")");
  ff_defined = true;
  ff_def_line = kw.line;
  std::string_view type;
  if (!expect_ident("BA_DEF_ \"VFrameFormat\"", "the attribute type", type)) return false;
  if (type == "ENUM") {
    std::string v;
    if (!expect_string("BA_DEF_ \"VFrameFormat\"", "an ENUM value", v)) return false;
    ff_enum.push_back(v);
    while (accept_punct(',')) {
      if (!expect_string("BA_DEF_ \"VFrameFormat\"", "an ENUM value", v)) return false;
      ff_enum.push_back(v);
    }
    return end_statement("BA_DEF_ \"VFrameFormat\"");
  }
  if (type == "STRING") return end_statement("BA_DEF_ \"VFrameFormat\"");
  return fail(kw.line,
              "BA_DEF_ \"VFrameFormat\": expected type ENUM (or STRING), got '" + show(type) + "'");
}

// A VFrameFormat value: an enum index or a name.
bool read_ff_value(Parser& p, const char* in, FrameFormatValue& v) {
  const Token& x = p.peek();
  if (x.kind == Tok::string) {
    v.name = unescape(p.next().text);
    return true;
  }
  v.by_index = true;
  return p.expect_uint(in, "the VFrameFormat value", UINT32_MAX, v.index);
}

bool Parser::parse_ba_def_def(const Token& kw) {
  std::string name;
  if (!expect_string("BA_DEF_DEF_", "the attribute name", name)) return false;
  if (name != "VFrameFormat") return skip_statement(kw);
  if (ff_default_set) return fail(kw.line, "BA_DEF_DEF_ \"VFrameFormat\" given a second time");
  ff_default_set = true;
  ff_default.line = kw.line;
  return read_ff_value(*this, "BA_DEF_DEF_ \"VFrameFormat\"", ff_default) &&
         end_statement("BA_DEF_DEF_ \"VFrameFormat\"");
}

// BA_ "name" [BU_ n | BO_ id | SG_ id s | EV_ n] value ;  Only BO_ "VFrameFormat" is read.
bool Parser::parse_ba(const Token& kw) {
  std::string name;
  if (!expect_string("BA_", "the attribute name", name)) return false;
  if (name != "VFrameFormat" || peek().kind != Tok::ident || peek().text != "BO_")
    return skip_statement(kw);
  next();
  uint64_t raw = 0;
  if (!expect_uint("BA_ \"VFrameFormat\" BO_", "the message identifier", UINT32_MAX, raw))
    return false;
  FrameFormatValue v;
  v.line = kw.line;
  if (!read_ff_value(*this, "BA_ \"VFrameFormat\"", v) || !end_statement("BA_ \"VFrameFormat\""))
    return false;
  if (raw == independent_signals_id) return true;
  const DbcMessage* m = message_by_dbc_id(raw);
  if (m == nullptr)
    return fail(kw.line, "BA_ \"VFrameFormat\" for message identifier " + std::to_string(raw) +
                             ", which no BO_ defines");
  v.id = m->id;
  for (const FrameFormatValue& o : ff_values)
    if (o.id == v.id)
      return fail(kw.line, "BA_ \"VFrameFormat\" for message " + m->name +
                               " given a second time (line " + std::to_string(o.line) + ")");
  ff_values.push_back(v);
  return true;
}

// SG_MUL_VAL_ id signal multiplexor ranges ;  Extended multiplexing: the message is marked.
bool Parser::parse_sg_mul_val(const Token& kw) {
  uint64_t raw = 0;
  if (!expect_uint("SG_MUL_VAL_", "the message identifier", UINT32_MAX, raw)) return false;
  if (raw != independent_signals_id) {
    DbcMessage* m = message_by_dbc_id(raw);
    if (m == nullptr)
      return fail(kw.line, "SG_MUL_VAL_ for message identifier " + std::to_string(raw) +
                               ", which no BO_ defines");
    if (m->unsupported.empty()) {
      m->unsupported = "extended multiplexing (SG_MUL_VAL_)";
      m->unsupported_line = kw.line;
    }
  }
  return skip_statement(kw);
}

bool Parser::finish() {
  auto ff_name = [&](const FrameFormatValue& v, std::string& out) -> bool {
    if (!v.by_index) {
      out = v.name;
      return true;
    }
    if (ff_enum.empty())
      return fail(
          v.line,
          "VFrameFormat value " + std::to_string(v.index) +
              " is an enum index, but no BA_DEF_ BO_ \"VFrameFormat\" ENUM lists the formats");
    if (v.index >= ff_enum.size())
      return fail(v.line, "VFrameFormat value " + std::to_string(v.index) + " is beyond the " +
                              std::to_string(ff_enum.size()) + " formats its BA_DEF_ lists");
    out = ff_enum[size_t(v.index)];  // below size(): fits size_t
    return true;
  };
  std::string default_format;
  if (ff_default_set && !ff_name(ff_default, default_format)) return false;
  for (DbcMessage& m : dbc.messages) {
    std::string format = default_format;
    for (const FrameFormatValue& v : ff_values)
      if (v.id == m.id && !ff_name(v, format)) return false;
    m.fd = format.find("_FD") !=
           std::string::npos;  // StandardCAN_FD, ExtendedCAN_FD (as canmatrix reads it)
    if (format == "J1939PG" && m.unsupported.empty()) {
      m.unsupported =
          "a J1939 message (VFrameFormat J1939PG): its identifier is matched by PGN, which qsmf "
          "does not do";
      m.unsupported_line = m.line;
    }
    if (m.fd ? !is_fd_len(m.len) : m.len > can_max_len)
      return fail(m.line, "BO_ " + m.name + ": " + std::to_string(m.len) + " bytes is " +
                              (m.fd ? "not a CAN FD length (0..8, 12, 16, 20, 24, 32, 48, 64)"
                                    : "more than a classical CAN frame holds (a CAN FD message "
                                      "needs BA_ \"VFrameFormat\" ..._CAN_FD)"));
    int muxers = 0;
    for (size_t i = 0; i < m.signals.size(); ++i) {
      const DbcSignalDef& d = m.signals[i];
      if (!layout_fits(d.signal, m.len))
        return fail(d.line, "SG_ " + d.name + ": bits " + std::to_string(d.signal.start_bit) + "|" +
                                std::to_string(d.signal.length) +
                                (d.signal.order == ByteOrder::intel ? "@1" : "@0") +
                                " do not fit message " + m.name + " of " + std::to_string(m.len) +
                                " bytes");
      if (d.signal.mux == MuxRole::multiplexor) {
        if (d.signal.type != SignalType::integer)
          return fail(d.line, "SG_ " + d.name + ": a multiplexor must be an integer signal");
        ++muxers;
        m.multiplexor = int(i);
      }
    }
    if (muxers > 1 && m.unsupported.empty()) {
      m.unsupported = "extended multiplexing (more than one multiplexor 'M')";
      m.unsupported_line = m.line;
    }
    if (muxers == 0)
      for (const DbcSignalDef& d : m.signals)
        if (d.signal.mux == MuxRole::multiplexed)
          return fail(d.line, "SG_ " + d.name + ": multiplexed (m" +
                                  std::to_string(d.signal.mux_value) + ") but message " + m.name +
                                  " has no multiplexor 'M'");
  }
  return true;
}

std::string list_names(const std::vector<std::string>& names) {
  std::string s;
  for (size_t i = 0; i < names.size() && i < 12; ++i) s += (i ? ", " : "") + names[i];
  if (names.size() > 12) s += ", ... (" + std::to_string(names.size()) + " in all)";
  return s.empty() ? "none" : s;
}

// Shortest text that reads back as the same double (std::to_chars without a precision).
std::string number(double v) { return shortest_double_text(v); }

std::string quoted_text(std::string_view s) {
  std::string o = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') o += '\\';
    o += c;
  }
  return o + "\"";
}

uint64_t dbc_id(FrameId id) { return id.extended ? (uint64_t(id.id) | dbc_extended_bit) : id.id; }

// The message a resolve_*() names, if the file has it and qsmf can read it; else why not.
const DbcMessage* usable_message(const Dbc& dbc, std::string_view name, std::string& why) {
  const DbcMessage* m = dbc.find(name);
  if (m == nullptr) {
    std::vector<std::string> names;
    for (const DbcMessage& x : dbc.messages) names.push_back(x.name);
    why = "no message '" + escape_text(name) + "' in " + dbc.file +
          " (messages: " + list_names(names) + ")";
    return nullptr;
  }
  if (!m->unsupported.empty()) {
    why = dbc.file + ":" + std::to_string(m->unsupported_line) + ": message " + m->name + ": " +
          m->unsupported + " is not supported";
    return nullptr;
  }
  return m;
}

}  // namespace

bool parse_dbc(std::string_view text, const std::string& filename, Dbc& out, std::string& error) {
  std::vector<Token> tokens;
  if (!tokenize(text, filename, tokens, error)) return false;
  Dbc dbc;
  dbc.file = filename;
  Parser p(tokens, filename, error, dbc);
  if (!p.parse()) return false;
  out = std::move(dbc);
  return true;
}

bool load_dbc(const std::string& path, Dbc& out, std::string& error) {
  std::ifstream f(path, std::ios::binary);
  if (!f) {
    error = path + ": cannot open the DBC file: " + strerror(errno);
    return false;
  }
  std::ostringstream ss;
  ss << f.rdbuf();
  if (f.bad()) {
    error = path + ": cannot read the DBC file: " + strerror(errno);
    return false;
  }
  return parse_dbc(ss.str(), path, out, error);
}

bool resolve_signal(const Dbc& dbc, std::string_view spec, std::string_view counter, DbcSource& out,
                    std::string& why) {
  return resolve_signal(dbc, spec, counter, DbcRange{}, out, why);
}

bool resolve_signal(const Dbc& dbc, std::string_view spec, std::string_view counter,
                    const DbcRange& range, DbcSource& out, std::string& why) {
  if (!valid_range(range)) {
    why = "the range [" + number(range.min) + "|" + number(range.max) +
          "] given for it needs finite min < max";
    return false;
  }
  const size_t dot = spec.find('.');
  if (dot == std::string_view::npos || dot == 0 || dot + 1 == spec.size()) {
    why = "expected MESSAGE.SIGNAL, got '" + escape_text(spec) + "'";
    return false;
  }
  const std::string_view mname = spec.substr(0, dot), sname = spec.substr(dot + 1);
  const DbcMessage* m = usable_message(dbc, mname, why);
  if (m == nullptr) return false;
  const std::string where = dbc.file + ":";
  const DbcSignalDef* s = m->find(sname);
  if (s == nullptr) {
    std::vector<std::string> names;
    for (const DbcSignalDef& x : m->signals) names.push_back(x.name);
    why = where + std::to_string(m->line) + ": message " + m->name + " has no signal '" +
          escape_text(sname) + "' (signals: " + list_names(names) + ")";
    return false;
  }
  const std::string sig_at =
      where + std::to_string(s->line) + ": signal " + m->name + "." + s->name + ": ";
  if (range.kind == DbcRange::Kind::dbc && s->signal.min > s->signal.max) {
    why = sig_at + "its range [" + number(s->signal.min) + "|" + number(s->signal.max) +
          "] has min > max, so every value would be refused";
    return false;
  }
  DbcSource src;
  src.id = m->id;
  src.len = m->len;
  src.fd = m->fd;
  src.value = with_range(s->signal, range);
  if (s->signal.mux == MuxRole::multiplexed)
    src.multiplexor = m->signals[size_t(m->multiplexor)].signal;
  if (!counter.empty()) {
    const DbcSignalDef* c = m->find(counter);
    if (c == nullptr) {
      why = where + std::to_string(m->line) + ": counter: message " + m->name + " has no signal '" +
            escape_text(counter) + "'";
      return false;
    }
    if (c == s) {
      why = sig_at + "the counter cannot be the filtered signal itself";
      return false;
    }
    src.has_counter = true;
    src.counter = c->signal;
    if (c->signal.type != SignalType::integer || c->signal.is_signed || c->signal.length > 32 ||
        c->signal.mux == MuxRole::multiplexed) {
      why =
          where + std::to_string(c->line) + ": counter " + m->name + "." + c->name +
          ": a rolling counter must be an unsigned, not multiplexed integer signal of 1 to 32 bits";
      return false;
    }
  }
  if (const char* e = setup_error(src)) {
    why = sig_at + e;
    return false;
  }
  out = src;
  return true;
}

bool parse_range(std::string_view text, DbcRange& out, std::string& why) {
  if (text == "off") {
    out = DbcRange{DbcRange::Kind::off, 0.0, 0.0};
    return true;
  }
  const std::string shown = "'" + escape_text(text) + "'";
  const size_t colon = text.find(':');
  if (colon == std::string_view::npos) {
    why = shown + " is not LO:HI or off";
    return false;
  }
  // One number reader for the three front ends, so that a range the node takes qsmf-filter takes
  // too: the config's form (from_chars, a leading '+' allowed), and "nan" and "inf" are read so
  // that the message below can say what is wrong with them.
  auto read = [](std::string_view v, double& x) {
    const char* b = v.data();
    const char* e = b + v.size();
    if (b != e && *b == '+') ++b;
    const auto r = read_double_text(b, e, x);
    return b != e && r.ec == std::errc() && r.ptr == e;
  };
  DbcRange r{DbcRange::Kind::bounds, 0.0, 0.0};
  if (!read(text.substr(0, colon), r.min) || !read(text.substr(colon + 1), r.max)) {
    why = shown + " is not LO:HI or off (LO and HI numbers, such as -40:40)";
    return false;
  }
  if (!valid_range(r)) {
    why = shown + " needs finite LO < HI (or off: no range)";
    return false;
  }
  out = r;
  return true;
}

std::string range_text(const DbcSignal& s) {
  if (!has_range(s)) return "no range";
  return "[" + number(s.min) + "|" + number(s.max) + "]";
}

bool resolve_output(const Dbc& dbc, std::string_view message, std::string_view value,
                    std::string_view derivative, std::string_view status, std::string_view counter,
                    DbcOutput& out, std::string& why) {
  const DbcMessage* m = usable_message(dbc, message, why);
  if (m == nullptr) return false;
  const std::string where = dbc.file + ":";
  DbcOutput o;
  o.id = m->id;
  o.len = m->len;
  o.fd = m->fd;
  struct Role {
    std::string_view name;
    const char* what;
    bool* has;
    DbcSignal* sig;
  } roles[] = {{value, "value", nullptr, &o.value},
               {derivative, "derivative", &o.has_derivative, &o.derivative},
               {status, "status", &o.has_status, &o.status},
               {counter, "counter", &o.has_counter, &o.counter}};
  std::vector<const DbcSignalDef*> used;
  for (const Role& r : roles) {
    if (r.name.empty()) continue;
    const DbcSignalDef* s = m->find(r.name);
    if (s == nullptr) {
      std::vector<std::string> names;
      for (const DbcSignalDef& x : m->signals) names.push_back(x.name);
      why = where + std::to_string(m->line) + ": output " + r.what + ": message " + m->name +
            " has no signal '" + escape_text(r.name) + "' (signals: " + list_names(names) + ")";
      return false;
    }
    for (const DbcSignalDef* u : used)
      if (u == s) {
        why = where + std::to_string(s->line) + ": output " + r.what + ": signal " + m->name + "." +
              s->name + " already receives another output";
        return false;
      }
    used.push_back(s);
    if (s->signal.min > s->signal.max) {
      why = where + std::to_string(s->line) + ": output " + r.what + " " + m->name + "." + s->name +
            ": its range has min > max";
      return false;
    }
    *r.sig = s->signal;
    if (r.has != nullptr) *r.has = true;
  }
  if (const char* e = setup_error(o)) {
    why = where + std::to_string(m->line) + ": output message " + m->name + ": " + e;
    return false;
  }
  out = o;
  return true;
}

std::string format_dbc(const Dbc& dbc, const std::vector<std::string>& comments) {
  std::string o;
  o += "VERSION \"\"\n\n\nNS_ "
       ":\n\tNS_DESC_\n\tCM_\n\tBA_DEF_\n\tBA_\n\tVAL_\n\tBA_DEF_DEF_\n\tSIG_VALTYPE_\n\nBS_:"
       "\n\nBU_:";
  for (const std::string& n : dbc.nodes) o += " " + n;
  o += "\n\n";
  bool any_fd = false;
  for (const DbcMessage& m : dbc.messages) {
    if (!m.unsupported.empty()) continue;
    any_fd = any_fd || m.fd;
    o += "\nBO_ " + std::to_string(dbc_id(m.id)) + " " + m.name + ": " + std::to_string(m.len) +
         " " + (m.transmitter.empty() ? "Vector__XXX" : m.transmitter) + "\n";
    for (const DbcSignalDef& d : m.signals) {
      const DbcSignal& s = d.signal;
      o += " SG_ " + d.name;
      if (s.mux == MuxRole::multiplexor) o += " M";
      if (s.mux == MuxRole::multiplexed) o += " m" + std::to_string(s.mux_value);
      o += " : " + std::to_string(s.start_bit) + "|" + std::to_string(s.length) + "@" +
           (s.order == ByteOrder::intel ? "1" : "0") + (s.is_signed ? "-" : "+") + " (" +
           number(s.factor) + "," + number(s.offset) + ") [" + number(s.min) + "|" + number(s.max) +
           "] " + quoted_text(d.unit) + " ";
      if (d.receivers.empty()) o += "Vector__XXX";
      for (size_t i = 0; i < d.receivers.size(); ++i) o += (i ? "," : "") + d.receivers[i];
      o += "\n";
    }
  }
  o += "\n\n";
  for (size_t i = 0; i < dbc.messages.size() && i < comments.size(); ++i)
    if (!comments[i].empty() && dbc.messages[i].unsupported.empty())
      o += "CM_ BO_ " + std::to_string(dbc_id(dbc.messages[i].id)) + " " +
           quoted_text(comments[i]) + ";\n";
  if (any_fd) {
    o += "BA_DEF_ BO_ \"VFrameFormat\" ENUM "
         "\"StandardCAN\",\"ExtendedCAN\",\"reserved\",\"J1939PG\",\"reserved\","
         "\"reserved\",\"reserved\",\"reserved\",\"reserved\",\"reserved\",\"reserved\","
         "\"reserved\",\"reserved\","
         "\"reserved\",\"StandardCAN_FD\",\"ExtendedCAN_FD\";\n";
    o += "BA_DEF_DEF_ \"VFrameFormat\" \"StandardCAN\";\n";
    for (const DbcMessage& m : dbc.messages)
      if (m.unsupported.empty())
        o += "BA_ \"VFrameFormat\" BO_ " + std::to_string(dbc_id(m.id)) + " " +
             (m.fd ? (m.id.extended ? "15" : "14") : (m.id.extended ? "1" : "0")) + ";\n";
  }
  for (const DbcMessage& m : dbc.messages)
    for (const DbcSignalDef& d : m.signals)
      if (d.signal.type != SignalType::integer && m.unsupported.empty())
        o += "SIG_VALTYPE_ " + std::to_string(dbc_id(m.id)) + " " + d.name + " : " +
             (d.signal.type == SignalType::float32 ? "1" : "2") + ";\n";
  return o;
}

}  // namespace qsmf::hal
