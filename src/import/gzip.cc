#include "import/gzip.h"

#include <zlib.h>

#include <algorithm>
#include <climits>

namespace adit {
namespace {

// Owns a z_stream so that every return path frees zlib's state.
class Inflater {
 public:
  Inflater() = default;
  ~Inflater() {
    if (initialised_) inflateEnd(&stream_);
  }
  Inflater(const Inflater&) = delete;
  Inflater& operator=(const Inflater&) = delete;

  // 16 + MAX_WBITS: expect a gzip header and trailer (not raw deflate, not zlib).
  bool Init() { return initialised_ = inflateInit2(&stream_, 16 + MAX_WBITS) == Z_OK; }
  z_stream& stream() { return stream_; }

 private:
  z_stream stream_{};
  bool initialised_ = false;
};

}  // namespace

bool IsGzip(std::string_view bytes) {
  return bytes.size() >= 2 && static_cast<unsigned char>(bytes[0]) == 0x1f &&
         static_cast<unsigned char>(bytes[1]) == 0x8b;
}

Outcome<std::string> Gunzip(std::string_view bytes, const std::string& name) {
  Inflater inflater;
  if (!inflater.Init()) return Error{name + ": gzip: cannot initialise zlib"};
  z_stream& z = inflater.stream();
  // zlib counts in uInt; feed the input in slices so files above 4 GiB would also work.
  const auto* next_in = reinterpret_cast<const Bytef*>(bytes.data());
  std::size_t left_in = bytes.size();
  std::string out;
  char buffer[1 << 16];
  for (;;) {
    if (z.avail_in == 0 && left_in > 0) {
      z.next_in = const_cast<Bytef*>(next_in);  // zlib's API is not const-correct
      z.avail_in = static_cast<uInt>(std::min<std::size_t>(left_in, UINT_MAX));
      next_in += z.avail_in;
      left_in -= z.avail_in;
    }
    z.next_out = reinterpret_cast<Bytef*>(buffer);
    z.avail_out = sizeof(buffer);
    const int rc = inflate(&z, Z_NO_FLUSH);
    out.append(buffer, sizeof(buffer) - z.avail_out);
    if (out.size() > kMaxGunzipBytes) return Error{name + ": gzip: decompressed data larger than 1 GiB"};
    if (rc == Z_STREAM_END) {
      // Another member may follow; anything else after the trailer is an error, not ignored.
      if (z.avail_in == 0 && left_in == 0) return out;
      if (inflateReset(&z) != Z_OK) return Error{name + ": gzip: cannot restart for the next member"};
      continue;
    }
    if (rc == Z_BUF_ERROR && z.avail_in == 0 && left_in == 0) {
      return Error{name + ": gzip: cut short (the compressed data ends before its trailer)"};
    }
    if (rc != Z_OK && rc != Z_BUF_ERROR) {
      return Error{name + ": gzip: damaged data (" + (z.msg != nullptr ? z.msg : "zlib error " + std::to_string(rc)) +
                   ")"};
    }
  }
}

}  // namespace adit
