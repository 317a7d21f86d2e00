// CRC-32C (Castagnoli), the checksum of every frame-log record. Written by hand: Debian 12
// has no maintained C/C++ CRC-32C library package (only a Python one), and the table-driven
// algorithm is 40 lines. Known-answer: Crc32c("123456789") == 0xE3069283 (RFC 3720 B.4).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string_view>

namespace adit {

// Extends `crc` (the value returned for the bytes before) over `size` more bytes.
// Start with crc = 0.
std::uint32_t Crc32cExtend(std::uint32_t crc, const void* data, std::size_t size);

inline std::uint32_t Crc32c(std::string_view bytes) {
  return Crc32cExtend(0, bytes.data(), bytes.size());
}

}  // namespace adit
