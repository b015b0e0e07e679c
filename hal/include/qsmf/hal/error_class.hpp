#pragma once
// The classes of a CAN error frame (CanFrame::error): the CAN_ERR_* bits that linux/can/error.h
// puts in its identifier, several at once, with the one name each has in the node's summary, its
// --stats keys (bus_error_class_<name>) and the fault tests. Freestanding, so the bits are
// repeated here; the SocketCAN backend and the fault tool check them against the kernel header.
#include <stdint.h>

namespace qsmf::hal {

struct ErrorClass {
  uint32_t bit;  // the class's bit in the error frame's identifier
  const char* name;
};

inline constexpr uint8_t error_class_count = 10;

// In bit order: row b is bit 1 << b.
inline constexpr ErrorClass error_classes[error_class_count] = {
    {1u << 0, "tx-timeout"},        // CAN_ERR_TX_TIMEOUT
    {1u << 1, "lost-arbitration"},  // CAN_ERR_LOSTARB
    {1u << 2, "controller"},        // CAN_ERR_CRTL
    {1u << 3, "protocol"},          // CAN_ERR_PROT
    {1u << 4, "transceiver"},       // CAN_ERR_TRX
    {1u << 5, "no-ack"},            // CAN_ERR_ACK
    {1u << 6, "bus-off"},           // CAN_ERR_BUSOFF
    {1u << 7, "bus-error"},         // CAN_ERR_BUSERROR
    {1u << 8, "restarted"},         // CAN_ERR_RESTARTED
    {1u << 9, "error-counter"},     // CAN_ERR_CNT (Linux 6.1+): TX/RX error counters present
};

namespace detail {
constexpr bool error_rows_in_order() {
  for (uint8_t b = 0; b < error_class_count; ++b)
    if (error_classes[b].bit != 1u << b) return false;
  return true;
}
}  // namespace detail
static_assert(detail::error_rows_in_order(), "error_classes: row b must be bit 1 << b");

}  // namespace qsmf::hal
