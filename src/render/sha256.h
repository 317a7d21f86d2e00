// SHA-256 (FIPS 180-4) of bytes, as 64 lower-case hex digits: the hash the mission report
// lists for every product file, the same digest `sha256sum` prints, so a reader can check a
// file with standard tools. No library in Debian's base set that adit already links offers
// it (libpng, zlib and libbz2 have only CRCs), and it is 80 lines.
#pragma once

#include <string>
#include <string_view>

namespace adit::render {

std::string Sha256Hex(std::string_view bytes);

}  // namespace adit::render
