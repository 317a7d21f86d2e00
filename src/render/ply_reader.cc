#include "render/ply_reader.h"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <vector>

#include "io/text_fields.h"

namespace adit::render {
namespace {

enum class Format { kAscii, kLittle, kBig };
enum class Type { kInt8, kUint8, kInt16, kUint16, kInt32, kUint32, kFloat32, kFloat64 };

constexpr std::size_t kHeaderBytesMax = 1 << 16;
constexpr double kListLengthMax = 1 << 16;  // vertices of one polygon

struct Property {
  std::string name;
  bool is_list = false;
  Type count_type = Type::kUint8;  // lists only
  Type type = Type::kFloat32;
};

struct Element {
  std::string name;
  std::uint64_t count = 0;
  std::vector<Property> properties;
};

struct Header {
  Format format = Format::kAscii;
  std::vector<Element> elements;
  std::size_t body_offset = 0;
};

bool ParseType(std::string_view word, Type* type) {
  static const struct {
    const char* a;
    const char* b;
    Type t;
  } kTypes[] = {{"char", "int8", Type::kInt8},     {"uchar", "uint8", Type::kUint8},    {"short", "int16", Type::kInt16},
                {"ushort", "uint16", Type::kUint16}, {"int", "int32", Type::kInt32},      {"uint", "uint32", Type::kUint32},
                {"float", "float32", Type::kFloat32}, {"double", "float64", Type::kFloat64}};
  for (const auto& t : kTypes) {
    if (word == t.a || word == t.b) {
      *type = t.t;
      return true;
    }
  }
  return false;
}

std::size_t SizeOf(Type t) {
  switch (t) {
    case Type::kInt8: case Type::kUint8: return 1;
    case Type::kInt16: case Type::kUint16: return 2;
    case Type::kInt32: case Type::kUint32: case Type::kFloat32: return 4;
    case Type::kFloat64: return 8;
  }
  return 1;
}

bool IsInteger(Type t) { return t != Type::kFloat32 && t != Type::kFloat64; }

// The fewest bytes one entry of `e` can take: binary, a list's count and each scalar;
// ascii, one character per value and one separator between values.
std::uint64_t MinEntryBytes(const Element& e, Format format) {
  std::uint64_t bytes = 0;
  for (const Property& p : e.properties) {
    bytes += format == Format::kAscii ? 2 : SizeOf(p.is_list ? p.count_type : p.type);
  }
  return format == Format::kAscii && bytes > 0 ? bytes - 1 : bytes;
}

// One header line (already split) into the header; an error message or "".
std::string HeaderLine(const std::vector<std::string_view>& w, Header* h, bool* have_format) {
  if (w[0] == "comment" || w[0] == "obj_info") return "";
  if (w[0] == "format") {
    if (w.size() != 3 || w[2] != "1.0") return "expected 'format ascii|binary_little_endian|binary_big_endian 1.0'";
    if (w[1] == "ascii") h->format = Format::kAscii;
    else if (w[1] == "binary_little_endian") h->format = Format::kLittle;
    else if (w[1] == "binary_big_endian") h->format = Format::kBig;
    else return "unknown format '" + std::string(w[1]) + "'";
    *have_format = true;
    return "";
  }
  if (w[0] == "element") {
    double count = 0;
    if (w.size() != 3 || !ParseFiniteDouble(w[2], &count) || count < 0 || count != std::floor(count) || count > 9e15) {
      return "expected 'element NAME COUNT' with a whole COUNT";
    }
    h->elements.push_back({std::string(w[1]), static_cast<std::uint64_t>(count), {}});
    return "";
  }
  if (w[0] == "property") {
    if (h->elements.empty()) return "a property before any element";
    Property p;
    if (w.size() == 5 && w[1] == "list") {
      p.is_list = true;
      if (!ParseType(w[2], &p.count_type) || !IsInteger(p.count_type) || !ParseType(w[3], &p.type)) {
        return "bad list types '" + std::string(w[2]) + " " + std::string(w[3]) + "'";
      }
      p.name = std::string(w[4]);
    } else if (w.size() == 3) {
      if (!ParseType(w[1], &p.type)) return "unknown property type '" + std::string(w[1]) + "'";
      p.name = std::string(w[2]);
    } else {
      return "expected 'property TYPE NAME' or 'property list COUNT_TYPE TYPE NAME'";
    }
    h->elements.back().properties.push_back(p);
    return "";
  }
  return "unknown header keyword '" + std::string(w[0]) + "'";
}

Outcome<Header> ParseHeader(std::string_view bytes, const std::string& name) {
  Header h;
  bool have_format = false;
  std::size_t start = 0;
  int line_number = 0;
  while (true) {
    const std::size_t end = bytes.find('\n', start);
    if (end == std::string_view::npos || end > kHeaderBytesMax) {
      return Error{name + ": no end_header in the first " + std::to_string(kHeaderBytesMax) + " bytes"};
    }
    std::string_view line = bytes.substr(start, end - start);
    start = end + 1;
    ++line_number;
    const std::string where = name + ":" + std::to_string(line_number) + ": ";
    if (line_number == 1) {
      if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
      if (line != "ply") return Error{name + ": not a PLY file (the first line is not 'ply')"};
      continue;
    }
    const std::vector<std::string_view> w = SplitWords(line);
    if (w.empty()) continue;
    if (w[0] == "end_header") break;
    const std::string why = HeaderLine(w, &h, &have_format);
    if (!why.empty()) return Error{where + why};
  }
  if (!have_format) return Error{name + ": the header has no format line"};
  h.body_offset = start;
  return h;
}

// Reads values of the body one at a time, ascii or binary.
class BodyReader {
 public:
  BodyReader(std::string_view body, Format format) : body_(body), format_(format) {}
  std::size_t remaining() const { return body_.size() - pos_; }

  bool Read(Type type, double* value) {
    if (format_ == Format::kAscii) return ReadWord(value);
    const std::size_t size = SizeOf(type);
    if (remaining() < size) return false;
    unsigned char b[8] = {};
    for (std::size_t i = 0; i < size; ++i) {
      b[i] = static_cast<unsigned char>(body_[pos_ + (format_ == Format::kLittle ? i : size - 1 - i)]);
    }
    pos_ += size;
    *value = Decode(type, b);
    return true;
  }

 private:
  static double Decode(Type type, const unsigned char* b) {
    std::uint64_t u = 0;
    for (int i = 7; i >= 0; --i) u = (u << 8) | b[i];
    switch (type) {
      case Type::kInt8: return static_cast<std::int8_t>(b[0]);
      case Type::kUint8: return b[0];
      case Type::kInt16: return static_cast<std::int16_t>(b[0] | (b[1] << 8));
      case Type::kUint16: return static_cast<std::uint16_t>(b[0] | (b[1] << 8));
      case Type::kInt32: return static_cast<std::int32_t>(static_cast<std::uint32_t>(u));
      case Type::kUint32: return static_cast<std::uint32_t>(u);
      case Type::kFloat32: {
        const std::uint32_t bits = static_cast<std::uint32_t>(u);
        float f;
        std::memcpy(&f, &bits, 4);
        return f;
      }
      case Type::kFloat64: {
        double d;
        std::memcpy(&d, &u, 8);
        return d;
      }
    }
    return 0.0;
  }

  bool ReadWord(double* value) {
    while (pos_ < body_.size() && std::strchr(" \t\r\n", body_[pos_]) != nullptr && body_[pos_] != '\0') ++pos_;
    const std::size_t start = pos_;
    while (pos_ < body_.size() && std::strchr(" \t\r\n", body_[pos_]) == nullptr) ++pos_;
    if (start == pos_) return false;
    return ParseFiniteDouble(body_.substr(start, pos_ - start), value);
  }

  std::string_view body_;
  Format format_;
  std::size_t pos_ = 0;
};

struct Reading {
  BodyReader* reader;
  PlyModel* model;
  std::string name;
};

std::string ReadVertices(const Element& e, Reading* r) {
  int xyz[3] = {-1, -1, -1};
  for (std::size_t i = 0; i < e.properties.size(); ++i) {
    for (int axis = 0; axis < 3; ++axis) {
      if (!e.properties[i].is_list && e.properties[i].name == std::string(1, static_cast<char>('x' + axis))) {
        xyz[axis] = static_cast<int>(i);
      }
    }
  }
  if (xyz[0] < 0 || xyz[1] < 0 || xyz[2] < 0) return "the vertex element has no x, y and z properties";
  r->model->mesh.vertices.reserve(e.count);
  for (std::uint64_t v = 0; v < e.count; ++v) {
    double values[3] = {0, 0, 0};
    for (std::size_t i = 0; i < e.properties.size(); ++i) {
      const Property& p = e.properties[i];
      double value = 0.0;
      double length = 1.0;
      if (p.is_list && !r->reader->Read(p.count_type, &length)) return "vertex " + std::to_string(v) + ": body ends early";
      if (p.is_list && (length < 0 || length > kListLengthMax)) return "vertex " + std::to_string(v) + ": bad list length";
      for (int k = 0; k < static_cast<int>(length); ++k) {
        if (!r->reader->Read(p.type, &value)) return "vertex " + std::to_string(v) + ": body ends early or a value is malformed";
      }
      for (int axis = 0; axis < 3; ++axis) {
        if (static_cast<int>(i) == xyz[axis]) values[axis] = value;
      }
    }
    r->model->mesh.vertices.emplace_back(static_cast<float>(values[0]), static_cast<float>(values[1]),
                                         static_cast<float>(values[2]));
  }
  return "";
}

std::string ReadFaces(const Element& e, Reading* r) {
  for (std::uint64_t f = 0; f < e.count; ++f) {
    const std::string where = "face " + std::to_string(f) + ": ";
    for (const Property& p : e.properties) {
      double length = 1.0;
      if (p.is_list && !r->reader->Read(p.count_type, &length)) return where + "body ends early";
      if (!(length >= 0 && length <= kListLengthMax && length == std::floor(length))) return where + "bad list length";
      const bool indices = p.is_list && (p.name == "vertex_indices" || p.name == "vertex_index");
      if (indices && length < 3) return where + "a polygon needs 3 vertices, has " + std::to_string(static_cast<int>(length));
      std::vector<std::uint32_t> polygon;
      for (int k = 0; k < static_cast<int>(length); ++k) {
        double value = 0.0;
        if (!r->reader->Read(p.type, &value)) return where + "body ends early or a value is malformed";
        if (!indices) continue;
        if (!(value >= 0 && value < 4294967295.0 && value == std::floor(value))) return where + "an index is not a whole number >= 0";
        polygon.push_back(static_cast<std::uint32_t>(value));
      }
      for (std::size_t k = 2; k < polygon.size(); ++k) r->model->mesh.triangles.push_back({polygon[0], polygon[k - 1], polygon[k]});
    }
  }
  return "";
}

std::string SkipElement(const Element& e, Reading* r) {
  for (std::uint64_t n = 0; n < e.count; ++n) {
    for (const Property& p : e.properties) {
      double value = 0.0, length = 1.0;
      if (p.is_list && !r->reader->Read(p.count_type, &length)) return e.name + " " + std::to_string(n) + ": body ends early";
      if (!(length >= 0 && length <= kListLengthMax)) return e.name + " " + std::to_string(n) + ": bad list length";
      for (int k = 0; k < static_cast<int>(length); ++k) {
        if (!r->reader->Read(p.type, &value)) return e.name + " " + std::to_string(n) + ": body ends early";
      }
    }
  }
  return "";
}

}  // namespace

Outcome<PlyModel> ParsePly(std::string_view bytes, const std::string& name) {
  Outcome<Header> header = ParseHeader(bytes, name);
  if (!header.ok()) return header.error();
  BodyReader reader(bytes.substr(header.value().body_offset), header.value().format);
  PlyModel model;
  Reading reading{&reader, &model, name};
  bool have_vertices = false;
  for (const Element& e : header.value().elements) {
    // A count beyond what the bytes left can hold is a lie; checked before reserving.
    const std::uint64_t entry_bytes = MinEntryBytes(e, header.value().format);
    if (entry_bytes > 0 && e.count > reader.remaining() / entry_bytes) {
      return Error{name + ": element '" + e.name + "' claims " + std::to_string(e.count) + " entries in " +
                   std::to_string(reader.remaining()) + " bytes"};
    }
    // An element without properties holds no bytes, so the check above bounds nothing:
    // skipping a count of 9e15 such entries one by one hung (render_ply_fuzz). As the mapping
    // reader (mapping/ply.cc) says, that is a malformed file.
    if (e.properties.empty()) {
      if (e.count == 0) continue;
      return Error{name + ": element '" + e.name + "' has entries but no properties"};
    }
    std::string why;
    if (e.name == "vertex" && !have_vertices) {
      why = ReadVertices(e, &reading);
      have_vertices = true;
    } else if (e.name == "face") {
      why = ReadFaces(e, &reading);
    } else {
      why = SkipElement(e, &reading);
    }
    if (!why.empty()) return Error{name + ": " + why};
  }
  if (!have_vertices) return Error{name + ": no vertex element"};
  const std::size_t n = model.mesh.vertices.size();
  for (std::size_t t = 0; t < model.mesh.triangles.size(); ++t) {
    for (std::uint32_t index : model.mesh.triangles[t]) {
      if (index >= n) {
        return Error{name + ": a face names vertex " + std::to_string(index) + " of " + std::to_string(n)};
      }
    }
  }
  return model;
}

}  // namespace adit::render
