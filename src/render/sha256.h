// SHA-256 (FIPS 180-4) of bytes, as 64 lower-case hex digits: the hash the mission report
// lists for every product file, the same digest `sha256sum` prints, so a reader can check a
// file with standard tools. No library in Debian's base set that adit already links offers
// it (libpng, zlib and libbz2 have only CRCs), and it is 80 lines.
#pragma once

#include <string>
#include <string_view>

#include <array>
#include <cstdint>

namespace adit::render {

// The digest of bytes given in pieces (a 292 MB frame log is hashed as it is read, 1 MiB at a
// time, not held whole): Update any number of times, then HexDigest once. The same digest as
// Sha256Hex of the concatenation.
class Sha256 {
 public:
  void Update(std::string_view bytes);
  std::string HexDigest();  // pads and finishes: call once, last

 private:
  std::array<std::uint32_t, 8> state_ = {0x6a09e667, 0xbb67ae85, 0x3c6ef372, 0xa54ff53a,
                                         0x510e527f, 0x9b05688c, 0x1f83d9ab, 0x5be0cd19};
  unsigned char block_[64] = {};  // the bytes of an unfinished block
  std::size_t block_size_ = 0;
  std::uint64_t total_bytes_ = 0;
};

std::string Sha256Hex(std::string_view bytes);

}  // namespace adit::render
