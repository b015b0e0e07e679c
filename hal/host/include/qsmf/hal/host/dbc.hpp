#pragma once
// Host only (hosted C++): a reader and a writer for DBC files (Vector's CAN database format), as
// much of it as selecting and decoding signals needs, and a strict refusal of everything else
// that would change what a signal means.
//
// Read: messages (BO_; 11-bit and 29-bit identifiers, bit 31 of the DBC identifier marking an
// extended one), their signals (SG_: start bit, length, Intel @1 / Motorola @0, +/-, factor,
// offset, [min|max], unit, receivers), simple multiplexing (the multiplexor "M", signals "mN"),
// IEEE float and double signals (SIG_VALTYPE_ 1 and 2), CAN FD messages of up to 64 bytes
// (BA_ "VFrameFormat" naming a ..._CAN_FD format, by enum index or by name, and its
// BA_DEF_DEF_ default), and the node list (BU_).
// Skipped, as real files carry them and they change no signal's bits: VERSION, NS_, BS_, CM_,
// VAL_TABLE_, VAL_, every other BA_DEF_ / BA_DEF_DEF_ / BA_ / BA_DEF_REL_ / BA_REL_ /
// BA_DEF_DEF_REL_ / BA_DEF_SGTYPE_ / BA_SGTYPE_, BO_TX_BU_, EV_ / ENVVAR_DATA_ / EV_DATA_,
// SIG_GROUP_, SIGTYPE_VALTYPE_, SGTYPE_ / SGTYPE_VAL_ / SIG_TYPE_REF_, CAT_DEF_ / CAT_ / FILTER,
// BU_SG_REL_ / BU_EV_REL_ / BU_BO_REL_, and Vector's VECTOR__INDEPENDENT_SIG_MSG pseudo-message
// (identifier 0xC0000000) with its signals.
// Parsed but not usable (resolve_signal() refuses such a signal with the reason and the line):
// extended multiplexing (an "mNM" signal or SG_MUL_VAL_ for the message), J1939 messages
// (VFrameFormat "J1939PG": their identifiers match by PGN, not exactly), a range with
// min > max.
// Refused, with "file:line: what": anything else that is not DBC (an unknown keyword, a missing
// ';', an unterminated string, a byte >= 0x80 outside a string), numbers out of range, a signal
// whose bits do not fit its message, a length of 0 or above 64, an IEEE signal whose length is
// not 32 / 64, duplicate messages or signals, multiplexed signals without a multiplexor, and
// SIG_VALTYPE_ or VFrameFormat entries naming a message or signal the file does not have. A file
// that parses has been read whole.
//
// Statements are read as tokens, so line breaks are free (a CM_ string may span lines), with
// two exceptions that follow how DBC files are written: the NS_ list is the indented lines after
// "NS_ :", and a signal's receivers are on its SG_ line (or continue after a comma).
#include <stddef.h>
#include <stdint.h>

#include <string>
#include <string_view>
#include <vector>

#include "qsmf/hal/dbc_output.hpp"
#include "qsmf/hal/dbc_signal.hpp"
#include "qsmf/hal/dbc_source.hpp"
#include "qsmf/hal/protocol.hpp"

namespace qsmf::hal {

struct DbcSignalDef {
  std::string name;
  std::string unit;
  std::vector<std::string> receivers;
  DbcSignal signal{};
  size_t line = 0;  // the SG_ line
};

struct DbcMessage {
  std::string name;
  FrameId id{};
  uint8_t len = 0;  // BO_ size in bytes
  bool fd = false;  // VFrameFormat is a CAN FD format
  std::string transmitter;
  std::vector<DbcSignalDef> signals;
  int multiplexor = -1;  // index into signals of the "M" signal, -1 if none
  size_t line = 0;       // the BO_ line
  // Why this message's signals cannot be read as qsmf reads them (empty: they can), and where.
  std::string unsupported;
  size_t unsupported_line = 0;
  const DbcSignalDef* find(std::string_view signal) const;
};

struct Dbc {
  std::string file;                // the name used in messages
  std::vector<std::string> nodes;  // BU_
  std::vector<DbcMessage> messages;
  const DbcMessage* find(std::string_view message) const;
  const DbcMessage* find(FrameId id) const;
};

// Parses text read from `filename` (used in messages only). false: error is "filename:line: what".
bool parse_dbc(std::string_view text, const std::string& filename, Dbc& out, std::string& error);
// Reads and parses a file; a file that cannot be read is an error naming it and strerror.
bool load_dbc(const std::string& path, Dbc& out, std::string& error);

// "MESSAGE.SIGNAL" and an optional counter signal of the same message (empty: none) into the
// plain-data DbcSource the decoder takes. false with why, e.g.
//   "wheels.dbc:14: signal 'Wheels.Left': extended multiplexing ..." or
//   "no message 'Wheel' in wheels.dbc (messages: Wheels, Status)".
bool resolve_signal(const Dbc& dbc, std::string_view message_dot_signal, std::string_view counter,
                    DbcSource& out, std::string& why);
// The same with the signal's [min|max] replaced by range (DbcRange::Kind::dbc: kept). A range
// that replaces the DBC's also makes a signal whose [min|max] has min > max usable.
bool resolve_signal(const Dbc& dbc, std::string_view message_dot_signal, std::string_view counter,
                    const DbcRange& range, DbcSource& out, std::string& why);

// A range override as every front end takes it (qsmf-filter and qsmf-tune --range, the node's
// range key): "LO:HI" (two numbers, finite, LO < HI) or "off". false with why, which quotes the
// text, e.g. "'5:1' needs finite LO < HI (or off: no range)"; the caller names the option or key.
bool parse_range(std::string_view text, DbcRange& out, std::string& why);

// "[-20|20]", as a DBC writes it, or "no range" for [0|0]: the range a signal is checked against.
std::string range_text(const DbcSignal& s);

// An output message of the DBC for DbcOutput (dbc_output.hpp): the message, the signal that
// receives the filtered value, and optionally the ones that receive the derivative, the status
// bits and a rolling counter (empty names: none). false with why, as resolve_signal says it.
bool resolve_output(const Dbc& dbc, std::string_view message, std::string_view value,
                    std::string_view derivative, std::string_view status, std::string_view counter,
                    DbcOutput& out, std::string& why);

// DBC text for dbc: VERSION, NS_, BS_, BU_, every supported BO_ with its SG_ (a message marked
// unsupported is left out: its extended multiplexing or J1939 format is not kept), CM_ comments
// given per message (by index into messages, may be empty), the BA_DEF_/BA_ for VFrameFormat
// when a message is FD, SIG_VALTYPE_ for IEEE signals. Numbers are written shortest round-trip.
std::string format_dbc(const Dbc& dbc, const std::vector<std::string>& message_comments = {});

}  // namespace qsmf::hal
