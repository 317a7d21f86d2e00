// SHA-256 against FIPS 180-2's examples (appendix B) and, at every padding boundary (55,
// 56, 63, 64, 65, 119, 120 bytes), against Python's hashlib on the same bytes.
#include <catch2/catch.hpp>
#include <string>

#include "render/sha256.h"

namespace adit::render {
namespace {

std::string Pattern(int n) {
  std::string s;
  for (int i = 0; i < n; ++i) s.push_back(static_cast<char>((i * 7 + 3) % 256));
  return s;
}

TEST_CASE("SHA-256 of the FIPS 180-2 examples") {
  CHECK(Sha256Hex("") == "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  CHECK(Sha256Hex("abc") == "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  CHECK(Sha256Hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq") ==
        "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  CHECK(Sha256Hex(std::string(1000000, 'a')) == "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

TEST_CASE("SHA-256 at the padding boundaries agrees with hashlib") {
  CHECK(Sha256Hex(Pattern(55)) == "e7313d333c272e639f790978283f9eb392e843d0f29b7016828bb1daa4aac70b");
  CHECK(Sha256Hex(Pattern(56)) == "4324d65f3c103567f5589c710bc08f8523f929a9272e3af36fc968e52abc6c27");
  CHECK(Sha256Hex(Pattern(63)) == "81c80242132f230c3bd41b3e63bbcff16107339549214a99614ff26664625055");
  CHECK(Sha256Hex(Pattern(64)) == "39e3d7b6b5d075d37d053ad89b24b41bef4f3c29760c84447cab3f3be1882241");
  CHECK(Sha256Hex(Pattern(65)) == "aacca6ff74fdbb296d165a45cecfa04e5127bc008770fbbdd48006f2d2fae95e");
  CHECK(Sha256Hex(Pattern(119)) == "9ce7368e4daf32341631b492e80359dc9f594b48453cd0dd5bf0b19279cc177e");
  CHECK(Sha256Hex(Pattern(120)) == "7836b787757e95e58b3ca5aec90b1b004e8deba1e50e9675af9cabf1a13a04b5");
  CHECK(Sha256Hex(Pattern(1000)) == "1e9bc38cbf860b9ec31918b065f9b52476c549a782e0e7990bed8ce3868d2371");
}

TEST_CASE("sha256 in pieces: any split gives the digest of the whole") {
  const std::string whole = Pattern(1000);
  const std::string expected = "1e9bc38cbf860b9ec31918b065f9b52476c549a782e0e7990bed8ce3868d2371";
  for (std::size_t piece : {1, 3, 63, 64, 65, 127, 999}) {
    Sha256 sha;
    for (std::size_t at = 0; at < whole.size(); at += piece) sha.Update(std::string_view(whole).substr(at, piece));
    INFO("pieces of " << piece);
    CHECK(sha.HexDigest() == expected);
  }
  Sha256 none;
  none.Update("");
  CHECK(none.HexDigest() == "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
}

}  // namespace
}  // namespace adit::render
