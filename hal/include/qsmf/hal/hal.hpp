#pragma once
// qsmf HAL, freestanding part: one include for the CAN frame type, CRC, protocol, codecs, channel.
#include "qsmf/hal/can_frame.hpp"
#include "qsmf/hal/channel.hpp"
#include "qsmf/hal/codec_status.hpp"
#include "qsmf/hal/crc8.hpp"
#include "qsmf/hal/decode.hpp"
#include "qsmf/hal/encode.hpp"
#include "qsmf/hal/encoder_codec.hpp"
#include "qsmf/hal/messages.hpp"
#include "qsmf/hal/protocol.hpp"
#include "qsmf/hal/sample.hpp"
#include "qsmf/hal/scale.hpp"
#include "qsmf/hal/ultrasonic_codec.hpp"
