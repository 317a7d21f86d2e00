// Little-endian encoding of fixed-width numbers, independent of the host's byte order.
// ByteReader never reads past its end: every Read* returns false instead.
#pragma once

#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>

namespace adit {

class ByteWriter {
 public:
  void U8(std::uint8_t v) { out_.push_back(static_cast<char>(v)); }
  void U16(std::uint16_t v) { Unsigned(v, 2); }
  void U32(std::uint32_t v) { Unsigned(v, 4); }
  void U64(std::uint64_t v) { Unsigned(v, 8); }
  void I64(std::int64_t v) { Unsigned(static_cast<std::uint64_t>(v), 8); }
  void F32(float v) {
    std::uint32_t bits;
    std::memcpy(&bits, &v, 4);
    U32(bits);
  }
  void F64(double v) {
    std::uint64_t bits;
    std::memcpy(&bits, &v, 8);
    U64(bits);
  }
  void Bytes(std::string_view bytes) { out_.append(bytes.data(), bytes.size()); }

  std::string& str() { return out_; }

 private:
  void Unsigned(std::uint64_t v, int size) {
    // The bytes in a local buffer, then one append: a frame log record is mostly F32s, and
    // one push_back per byte (each with its own capacity check) was the encoder's cost.
    char bytes[8];
    for (int i = 0; i < size; ++i) bytes[i] = static_cast<char>((v >> (8 * i)) & 0xFFu);
    out_.append(bytes, static_cast<std::size_t>(size));
  }
  std::string out_;
};

class ByteReader {
 public:
  explicit ByteReader(std::string_view bytes) : bytes_(bytes) {}

  bool U8(std::uint8_t* v) { return Unsigned(v, 1); }
  bool U16(std::uint16_t* v) { return Unsigned(v, 2); }
  bool U32(std::uint32_t* v) { return Unsigned(v, 4); }
  bool U64(std::uint64_t* v) { return Unsigned(v, 8); }
  bool I64(std::int64_t* v) {
    std::uint64_t bits;
    if (!U64(&bits)) return false;
    *v = static_cast<std::int64_t>(bits);
    return true;
  }
  bool F32(float* v) {
    std::uint32_t bits;
    if (!U32(&bits)) return false;
    std::memcpy(v, &bits, 4);
    return true;
  }
  bool F64(double* v) {
    std::uint64_t bits;
    if (!U64(&bits)) return false;
    std::memcpy(v, &bits, 8);
    return true;
  }
  bool Bytes(std::size_t size, std::string_view* out) {
    if (remaining() < size) return false;
    *out = bytes_.substr(pos_, size);
    pos_ += size;
    return true;
  }
  std::size_t pos() const { return pos_; }
  std::size_t remaining() const { return bytes_.size() - pos_; }

 private:
  template <class T>
  bool Unsigned(T* v, std::size_t size) {
    if (remaining() < size) return false;
    std::uint64_t value = 0;
    for (std::size_t i = 0; i < size; ++i) {
      value |= static_cast<std::uint64_t>(static_cast<unsigned char>(bytes_[pos_ + i])) << (8 * i);
    }
    pos_ += size;
    *v = static_cast<T>(value);
    return true;
  }
  std::string_view bytes_;
  std::size_t pos_ = 0;
};

}  // namespace adit
