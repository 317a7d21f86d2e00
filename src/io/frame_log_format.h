// The binary frame log: a versioned header with the sensor table, then one record per
// frame, each with its own length and CRC-32C. Specified in docs/formats.md; this header
// holds the constants and the in-memory encoders both the writer and the tests use.
#pragma once

#include <cstdint>
#include <string>

#include "base/frame.h"

namespace adit {

constexpr char kFrameLogMagic[8] = {'A', 'D', 'I', 'T', 'L', 'O', 'G', '\0'};
constexpr std::uint16_t kFrameLogVersion = 1;
// length u32 + type u8 + time i64, before the payload; CRC u32 after it.
constexpr std::size_t kRecordPrefixBytes = 13;
constexpr std::size_t kRecordCrcBytes = 4;
// The largest payload: a tilt scan of kMaxBeamsPerScan beams is 8 + 26 + 4 * 8192 bytes.
constexpr std::uint32_t kMaxPayloadBytes = 40000;

// Header bytes: magic, version, sensor table, header CRC.
std::string EncodeFrameLogHeader(const SensorTable& sensors);

// One record: prefix, payload, CRC.
std::string EncodeFrameRecord(const Frame& frame);

}  // namespace adit
