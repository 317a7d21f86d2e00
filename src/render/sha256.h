// SHA-256 (FIPS 180-4) of bytes, as 64 lower-case hex digits: the hash the mission report
// lists for every product file, the same digest `sha256sum` prints, so a reader can check a
// file with standard tools. The only file that includes OpenSSL (libcrypto): its SHA-256
// uses the CPU's SHA extensions where there are any. The hand-written one this replaced was
// 10 % of a closed-loop mathies run, hashing its 292 MB frame log (docs/benchmarks.md).
#pragma once

#include <string>
#include <string_view>

struct evp_md_ctx_st;  // OpenSSL's EVP_MD_CTX, kept out of this header

namespace adit::render {

// The digest of bytes given in pieces (a 292 MB frame log is hashed as it is read, 1 MiB at a
// time, not held whole): Update any number of times, then HexDigest once. The same digest as
// Sha256Hex of the concatenation.
class Sha256 {
 public:
  Sha256();
  ~Sha256();
  Sha256(const Sha256&) = delete;
  Sha256& operator=(const Sha256&) = delete;

  void Update(std::string_view bytes);
  std::string HexDigest();  // pads and finishes: call once, last

 private:
  evp_md_ctx_st* context_;
};

std::string Sha256Hex(std::string_view bytes);

}  // namespace adit::render
