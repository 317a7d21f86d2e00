#include "render/sha256.h"

#include <openssl/evp.h>

#include "base/check.h"

namespace adit::render {

// libcrypto fails these only without memory or with a broken build: invariants, not input.
Sha256::Sha256() : context_(EVP_MD_CTX_new()) {
  ADIT_CHECK(context_ != nullptr);
  ADIT_CHECK(EVP_DigestInit_ex(context_, EVP_sha256(), nullptr) == 1);
}

Sha256::~Sha256() { EVP_MD_CTX_free(context_); }

void Sha256::Update(std::string_view bytes) {
  if (bytes.empty()) return;
  ADIT_CHECK(EVP_DigestUpdate(context_, bytes.data(), bytes.size()) == 1);
}

std::string Sha256::HexDigest() {
  unsigned char digest[EVP_MAX_MD_SIZE];
  unsigned int size = 0;
  ADIT_CHECK(EVP_DigestFinal_ex(context_, digest, &size) == 1);
  static constexpr char kHex[] = "0123456789abcdef";
  std::string hex;
  hex.reserve(2 * size);
  for (unsigned int i = 0; i < size; ++i) {
    hex.push_back(kHex[digest[i] >> 4]);
    hex.push_back(kHex[digest[i] & 0xf]);
  }
  return hex;
}

std::string Sha256Hex(std::string_view bytes) {
  Sha256 sha;
  sha.Update(bytes);
  return sha.HexDigest();
}

}  // namespace adit::render
