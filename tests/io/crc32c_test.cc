// CRC-32C against published known answers (RFC 3720 B.4, iSCSI) and the law that
// extending in pieces equals one pass.
#include <catch2/catch.hpp>

#include <string>

#include "io/crc32c.h"

namespace adit {

TEST_CASE("crc32c matches the RFC 3720 check value") {
  CHECK(Crc32c("123456789") == 0xE3069283u);
  CHECK(Crc32c(std::string(32, '\0')) == 0x8A9136AAu);
  CHECK(Crc32c(std::string(32, '\xff')) == 0x62A8AB43u);
  CHECK(Crc32c("") == 0u);
}

TEST_CASE("crc32c extended in pieces equals one pass") {
  const std::string text = "The quick brown fox jumps over the lazy dog, twice over.";
  for (std::size_t cut = 0; cut <= text.size(); ++cut) {
    const std::uint32_t first = Crc32cExtend(0, text.data(), cut);
    CHECK(Crc32cExtend(first, text.data() + cut, text.size() - cut) == Crc32c(text));
  }
}

}  // namespace adit
