// gzip decompression (import/gzip.h): round trip of data compressed here with zlib, several
// concatenated members, and clear errors for data cut short, damaged, or followed by junk.
#include <catch2/catch.hpp>

#include <zlib.h>

#include <string>

#include "import/gzip.h"

namespace adit {
namespace {

// gzip-compresses `text` with zlib (window bits 16 + 15: a gzip wrapper).
std::string Gzip(const std::string& text) {
  z_stream z{};
  REQUIRE(deflateInit2(&z, 9, Z_DEFLATED, 16 + MAX_WBITS, 8, Z_DEFAULT_STRATEGY) == Z_OK);
  std::string out(deflateBound(&z, text.size()) + 32, '\0');
  z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(text.data()));
  z.avail_in = static_cast<uInt>(text.size());
  z.next_out = reinterpret_cast<Bytef*>(out.data());
  z.avail_out = static_cast<uInt>(out.size());
  REQUIRE(deflate(&z, Z_FINISH) == Z_STREAM_END);
  out.resize(z.total_out);
  deflateEnd(&z);
  return out;
}

std::string Text() {
  std::string text;
  for (int i = 0; i < 5000; ++i) text += "ODOM " + std::to_string(i) + " 0 0 0 0 0 " + std::to_string(i) + " h 0\n";
  return text;
}

TEST_CASE("gzip magic is recognised", "[gzip]") {
  CHECK(IsGzip(Gzip("x")));
  CHECK_FALSE(IsGzip("ODOM 1 2 3"));
  CHECK_FALSE(IsGzip("\x1f"));
  CHECK_FALSE(IsGzip(""));
}

TEST_CASE("gzip round trip, one member and two", "[gzip]") {
  const std::string text = Text();
  Outcome<std::string> one = Gunzip(Gzip(text), "a.gz");
  REQUIRE(one.ok());
  CHECK(one.value() == text);
  Outcome<std::string> two = Gunzip(Gzip(text) + Gzip("tail\n"), "b.gz");
  REQUIRE(two.ok());
  CHECK(two.value() == text + "tail\n");
}

TEST_CASE("gzip cut short is an error naming the file", "[gzip]") {
  const std::string gz = Gzip(Text());
  for (std::size_t keep : {std::size_t{10}, gz.size() / 2, gz.size() - 1}) {
    Outcome<std::string> out = Gunzip(gz.substr(0, keep), "cut.gz");
    REQUIRE_FALSE(out.ok());
    CHECK(out.error().message == "cut.gz: gzip: cut short (the compressed data ends before its trailer)");
  }
}

TEST_CASE("damaged gzip data or junk after it is an error", "[gzip]") {
  std::string gz = Gzip(Text());
  std::string damaged = gz;
  damaged[gz.size() - 6] ^= 0x55;  // in the CRC-32 of the trailer
  Outcome<std::string> out = Gunzip(damaged, "bad.gz");
  REQUIRE_FALSE(out.ok());
  CHECK(out.error().message == "bad.gz: gzip: damaged data (incorrect data check)");
  Outcome<std::string> junk = Gunzip(gz + "junk", "junk.gz");
  REQUIRE_FALSE(junk.ok());
  CHECK(junk.error().message.rfind("junk.gz: gzip: ", 0) == 0);
}

}  // namespace
}  // namespace adit
