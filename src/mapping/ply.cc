#include "mapping/ply.h"

#include <cctype>
#include <charconv>
#include <cstring>
#include <cmath>
#include <cstdint>
#include <vector>

#include "io/byte_io.h"
#include "io/text_fields.h"

namespace adit::mapping {
namespace {

constexpr double kFloatMax = 3.0e38;  // below FLT_MAX (3.40e38): the float is finite
constexpr std::size_t kHeaderBytesMax = 65536;
constexpr std::uint64_t kCountMax = 1000000000;  // a billion elements: beyond any file we read

enum class PlyType : std::uint8_t { kInt8, kUint8, kInt16, kUint16, kInt32, kUint32, kFloat32, kFloat64 };

struct PlyProperty {
  std::string name;
  PlyType type = PlyType::kFloat32;  // the item type for a list
  bool is_list = false;
  PlyType count_type = PlyType::kUint8;
};

struct PlyElement {
  std::string name;
  std::uint64_t count = 0;
  std::vector<PlyProperty> properties;
};

struct PlyHeader {
  bool ascii = false;
  std::vector<PlyElement> elements;
  std::size_t body_offset = 0;
};

std::string Header(std::size_t vertices, std::size_t faces) {
  std::string h = "ply\nformat binary_little_endian 1.0\ncomment adit volumetric map: map frame, metres\n";
  h += "element vertex " + std::to_string(vertices) + "\nproperty float x\nproperty float y\nproperty float z\n";
  if (faces > 0) h += "element face " + std::to_string(faces) + "\nproperty list uchar uint vertex_indices\n";
  return h + "end_header\n";
}

Status CheckVertex(const Eigen::Vector3d& p, std::size_t i, const char* what) {
  if (!p.allFinite()) return Error{std::string(what) + " " + std::to_string(i) + " is not finite (NaN or infinity)"};
  if (p.cwiseAbs().maxCoeff() > kFloatMax) {
    return Error{std::string(what) + " " + std::to_string(i) + " is beyond the range of a PLY float"};
  }
  return std::nullopt;
}

void WriteVertices(const std::vector<Eigen::Vector3d>& points, ByteWriter* w) {
  for (const Eigen::Vector3d& p : points) {
    w->F32(static_cast<float>(p.x()));
    w->F32(static_cast<float>(p.y()));
    w->F32(static_cast<float>(p.z()));
  }
}

bool ParseType(std::string_view word, PlyType* type) {
  struct Name {
    const char* a;
    const char* b;
    PlyType type;
  };
  static const Name kNames[] = {{"char", "int8", PlyType::kInt8},       {"uchar", "uint8", PlyType::kUint8},
                                {"short", "int16", PlyType::kInt16},    {"ushort", "uint16", PlyType::kUint16},
                                {"int", "int32", PlyType::kInt32},      {"uint", "uint32", PlyType::kUint32},
                                {"float", "float32", PlyType::kFloat32}, {"double", "float64", PlyType::kFloat64}};
  for (const Name& n : kNames) {
    if (word == n.a || word == n.b) {
      *type = n.type;
      return true;
    }
  }
  return false;
}

std::size_t SizeOf(PlyType type) {
  switch (type) {
    case PlyType::kInt8:
    case PlyType::kUint8: return 1;
    case PlyType::kInt16:
    case PlyType::kUint16: return 2;
    case PlyType::kInt32:
    case PlyType::kUint32:
    case PlyType::kFloat32: return 4;
    case PlyType::kFloat64: return 8;
  }
  return 8;
}

bool IsInteger(PlyType type) { return type != PlyType::kFloat32 && type != PlyType::kFloat64; }

// The range of an integer type (an ASCII value must fit its declared type, as binary ones do).
std::int64_t MinOf(PlyType type) {
  switch (type) {
    case PlyType::kInt8: return -128;
    case PlyType::kInt16: return -32768;
    case PlyType::kInt32: return INT32_MIN;
    default: return 0;
  }
}
std::int64_t MaxOf(PlyType type) {
  switch (type) {
    case PlyType::kInt8: return 127;
    case PlyType::kUint8: return 255;
    case PlyType::kInt16: return 32767;
    case PlyType::kUint16: return 65535;
    case PlyType::kInt32: return INT32_MAX;
    default: return UINT32_MAX;
  }
}

// One header line (already split into words) into the header; false with *why on error.
bool HeaderLine(const std::vector<std::string_view>& w, PlyHeader* h, bool* have_format, std::string* why) {
  if (w[0] == "comment" || w[0] == "obj_info") return true;
  if (w[0] == "format") {
    if (w.size() != 3 || w[2] != "1.0") return (*why = "expected 'format <kind> 1.0'", false);
    if (w[1] == "ascii") {
      h->ascii = true;
    } else if (w[1] == "binary_little_endian") {
      h->ascii = false;
    } else if (w[1] == "binary_big_endian") {
      return (*why = "binary_big_endian is not supported (write little-endian or ascii)", false);
    } else {
      return (*why = "unknown format '" + std::string(w[1]) + "'", false);
    }
    *have_format = true;
    return true;
  }
  if (w[0] == "element") {
    std::uint64_t count = 0;
    if (w.size() != 3 || std::from_chars(w[2].data(), w[2].data() + w[2].size(), count).ec != std::errc() ||
        count > kCountMax) {
      return (*why = "expected 'element <name> <count>' with a count <= 1e9", false);
    }
    h->elements.push_back({std::string(w[1]), count, {}});
    return true;
  }
  if (w[0] == "property") {
    if (h->elements.empty()) return (*why = "a property before any element", false);
    PlyProperty p;
    if (w.size() == 5 && w[1] == "list") {
      p.is_list = true;
      if (!ParseType(w[2], &p.count_type) || !IsInteger(p.count_type) || !ParseType(w[3], &p.type)) {
        return (*why = "unknown list types '" + std::string(w[2]) + " " + std::string(w[3]) + "'", false);
      }
      p.name = std::string(w[4]);
    } else if (w.size() == 3) {
      if (!ParseType(w[1], &p.type)) return (*why = "unknown property type '" + std::string(w[1]) + "'", false);
      p.name = std::string(w[2]);
    } else {
      return (*why = "expected 'property <type> <name>' or 'property list <count> <item> <name>'", false);
    }
    h->elements.back().properties.push_back(p);
    return true;
  }
  return (*why = "unknown header keyword '" + std::string(w[0]) + "'", false);
}

Outcome<PlyHeader> ParseHeader(std::string_view bytes, const std::string& name) {
  if (bytes.substr(0, 4) != "ply\n" && bytes.substr(0, 5) != "ply\r\n") return Error{name + ": not a PLY file (no 'ply' line)"};
  PlyHeader h;
  bool have_format = false;
  std::size_t pos = 0;
  for (int line = 1;; ++line) {
    const std::size_t end = bytes.find('\n', pos);
    if (end == std::string_view::npos || end > kHeaderBytesMax) {
      return Error{name + ": no end_header within the first " + std::to_string(kHeaderBytesMax) + " bytes"};
    }
    std::string_view text = bytes.substr(pos, end - pos);
    if (!text.empty() && text.back() == '\r') text.remove_suffix(1);
    pos = end + 1;
    if (line == 1) continue;  // "ply"
    if (text == "end_header") break;
    const std::vector<std::string_view> words = SplitWords(text);
    if (words.empty()) continue;
    std::string why;
    if (!HeaderLine(words, &h, &have_format, &why)) return Error{name + ":" + std::to_string(line) + ": " + why};
  }
  if (!have_format) return Error{name + ": the header has no format line"};
  h.body_offset = pos;
  return h;
}

// Values of the body, binary or ASCII, as doubles (every PLY integer fits exactly).
class BodyReader {
 public:
  BodyReader(std::string_view body, bool ascii) : body_(body), bytes_(body), ascii_(ascii) {}

  bool Read(PlyType type, double* value, std::string* why) {
    return ascii_ ? ReadText(type, value, why) : ReadBinary(type, value, why);
  }
  std::size_t remaining() const { return ascii_ ? body_.size() - text_pos_ : bytes_.remaining(); }
  std::size_t offset() const { return ascii_ ? text_pos_ : bytes_.pos(); }
  bool ascii() const { return ascii_; }
  bool AtEnd() {
    if (!ascii_) return bytes_.remaining() == 0;
    while (text_pos_ < body_.size() && std::isspace(static_cast<unsigned char>(body_[text_pos_]))) ++text_pos_;
    return text_pos_ == body_.size();
  }

 private:
  bool ReadBinary(PlyType type, double* value, std::string* why) {
    std::uint8_t u8 = 0;
    std::uint16_t u16 = 0;
    std::uint32_t u32 = 0;
    std::uint64_t u64 = 0;
    float f = 0.0f;
    bool ok = false;
    switch (type) {
      case PlyType::kInt8: ok = bytes_.U8(&u8), *value = static_cast<std::int8_t>(u8); break;
      case PlyType::kUint8: ok = bytes_.U8(&u8), *value = u8; break;
      case PlyType::kInt16: ok = bytes_.U16(&u16), *value = static_cast<std::int16_t>(u16); break;
      case PlyType::kUint16: ok = bytes_.U16(&u16), *value = u16; break;
      case PlyType::kInt32: ok = bytes_.U32(&u32), *value = static_cast<std::int32_t>(u32); break;
      case PlyType::kUint32: ok = bytes_.U32(&u32), *value = u32; break;
      case PlyType::kFloat32: ok = bytes_.F32(&f), *value = f; break;
      case PlyType::kFloat64: ok = bytes_.U64(&u64), std::memcpy(value, &u64, 8); break;
    }
    if (!ok) *why = "the file ends inside the data";
    return ok;
  }

  bool ReadText(PlyType type, double* value, std::string* why) {
    while (text_pos_ < body_.size() && std::isspace(static_cast<unsigned char>(body_[text_pos_]))) ++text_pos_;
    std::size_t end = text_pos_;
    while (end < body_.size() && !std::isspace(static_cast<unsigned char>(body_[end]))) ++end;
    const std::string_view word = body_.substr(text_pos_, end - text_pos_);
    text_pos_ = end;
    if (word.empty()) return (*why = "the file ends inside the data", false);
    if (IsInteger(type)) {
      std::int64_t v = 0;
      const auto r = std::from_chars(word.data(), word.data() + word.size(), v);
      if (r.ec != std::errc() || r.ptr != word.data() + word.size()) {
        return (*why = "'" + std::string(word) + "' is not an integer", false);
      }
      if (v < MinOf(type) || v > MaxOf(type)) return (*why = "'" + std::string(word) + "' does not fit its type", false);
      *value = static_cast<double>(v);
      return true;
    }
    if (!ParseFiniteDouble(word, value)) return (*why = "'" + std::string(word) + "' is not a finite number", false);
    return true;
  }

  std::string_view body_;
  ByteReader bytes_;
  bool ascii_;
  std::size_t text_pos_ = 0;
};

// The fewest bytes one instance of `e` can take, to bound its count before allocating.
std::size_t MinBytes(const PlyElement& e, bool ascii) {
  std::size_t n = 0;
  for (const PlyProperty& p : e.properties) n += ascii ? 2 : SizeOf(p.is_list ? p.count_type : p.type);
  return n;
}

struct ElementRoles {
  int x = -1, y = -1, z = -1, indices = -1;
};

ElementRoles RolesOf(const PlyElement& e) {
  ElementRoles r;
  for (int i = 0; i < static_cast<int>(e.properties.size()); ++i) {
    const PlyProperty& p = e.properties[i];
    if (p.is_list) {
      if (p.name == "vertex_indices" || p.name == "vertex_index") r.indices = i;
    } else if (p.name == "x") {
      r.x = i;
    } else if (p.name == "y") {
      r.y = i;
    } else if (p.name == "z") {
      r.z = i;
    }
  }
  return r;
}

// Reads every instance of `e`; vertices and faces go into *mesh.
Status ReadElement(const PlyElement& e, BodyReader* body, const std::string& name, TriangleMesh* mesh) {
  const bool is_vertex = e.name == "vertex", is_face = e.name == "face";
  const ElementRoles roles = RolesOf(e);
  if (is_vertex && (roles.x < 0 || roles.y < 0 || roles.z < 0)) return Error{name + ": the vertex element lacks x, y or z"};
  const std::size_t min_bytes = MinBytes(e, body->ascii());
  if (min_bytes == 0 && e.count > 0) return Error{name + ": element '" + e.name + "' has entries but no properties"};
  if (min_bytes > 0 && e.count > body->remaining() / min_bytes + (body->ascii() ? 1 : 0)) {
    return Error{name + ": element '" + e.name + "' claims " + std::to_string(e.count) + " entries; the file is too short"};
  }
  if (is_vertex) mesh->vertices_m.reserve(e.count);
  if (is_face) mesh->faces.reserve(e.count);
  std::string why;
  for (std::uint64_t i = 0; i < e.count; ++i) {
    Eigen::Vector3d p = Eigen::Vector3d::Zero();
    std::array<std::uint32_t, 3> face{};
    bool have_face = false;
    for (int k = 0; k < static_cast<int>(e.properties.size()); ++k) {
      const PlyProperty& prop = e.properties[k];
      const std::string where = name + ": " + e.name + " " + std::to_string(i) + " near body byte " +
                                std::to_string(body->offset()) + ": ";
      double value = 0.0;
      if (!prop.is_list) {
        if (!body->Read(prop.type, &value, &why)) return Error{where + why};
        if (k == roles.x) p.x() = value;
        if (k == roles.y) p.y() = value;
        if (k == roles.z) p.z() = value;
        continue;
      }
      double count = 0.0;
      if (!body->Read(prop.count_type, &count, &why)) return Error{where + why};
      if (count < 0) return Error{where + "a negative list length"};
      const bool indices = is_face && k == roles.indices;
      if (indices && count != 3) return Error{where + "a face of " + std::to_string(static_cast<std::int64_t>(count)) + " vertices; only triangles are read"};
      const std::int64_t items = static_cast<std::int64_t>(count);  // <= UINT32_MAX by type
      for (std::int64_t j = 0; j < items; ++j) {
        if (!body->Read(prop.type, &value, &why)) return Error{where + why};
        if (!indices) continue;
        if (!(value >= 0 && value < static_cast<double>(mesh->vertices_m.size()) && value == std::floor(value))) {
          return Error{where + "index " + std::to_string(static_cast<std::int64_t>(value)) + " names no vertex (there are " +
                       std::to_string(mesh->vertices_m.size()) + ")"};
        }
        face[j] = static_cast<std::uint32_t>(value);
      }
      have_face = indices;
    }
    if (is_vertex) {
      if (!p.allFinite()) return Error{name + ": vertex " + std::to_string(i) + " is not finite (NaN or infinity)"};
      mesh->vertices_m.push_back(p);
    }
    if (have_face) mesh->faces.push_back(face);
  }
  return std::nullopt;
}

}  // namespace

Outcome<std::string> CloudPlyBytes(const PointCloud3& cloud) {
  if (cloud.points_m.empty()) return Error{"point cloud is empty: nothing to write"};
  for (std::size_t i = 0; i < cloud.points_m.size(); ++i) {
    if (Status s = CheckVertex(cloud.points_m[i], i, "point")) return *s;
  }
  ByteWriter w;
  w.Bytes(Header(cloud.points_m.size(), 0));
  WriteVertices(cloud.points_m, &w);
  return std::move(w.str());
}

Outcome<std::string> MeshPlyBytes(const TriangleMesh& mesh) {
  if (mesh.vertices_m.empty()) return Error{"mesh has no vertices: nothing to write"};
  if (mesh.faces.empty()) return Error{"mesh has no faces (" + std::to_string(mesh.vertices_m.size()) + " vertices): nothing to write"};
  for (std::size_t i = 0; i < mesh.vertices_m.size(); ++i) {
    if (Status s = CheckVertex(mesh.vertices_m[i], i, "mesh vertex")) return *s;
  }
  for (std::size_t i = 0; i < mesh.faces.size(); ++i) {
    for (std::uint32_t v : mesh.faces[i]) {
      if (v >= mesh.vertices_m.size()) {
        return Error{"mesh face " + std::to_string(i) + " names vertex " + std::to_string(v) + " of " +
                     std::to_string(mesh.vertices_m.size())};
      }
    }
  }
  ByteWriter w;
  w.Bytes(Header(mesh.vertices_m.size(), mesh.faces.size()));
  WriteVertices(mesh.vertices_m, &w);
  for (const std::array<std::uint32_t, 3>& f : mesh.faces) {
    w.U8(3);
    for (std::uint32_t v : f) w.U32(v);
  }
  return std::move(w.str());
}

Outcome<TriangleMesh> ParsePly(std::string_view bytes, const std::string& name) {
  Outcome<PlyHeader> header = ParseHeader(bytes, name);
  if (!header.ok()) return header.error();
  const PlyHeader& h = header.value();
  BodyReader body(bytes.substr(h.body_offset), h.ascii);
  TriangleMesh mesh;
  bool have_vertex = false;
  for (const PlyElement& e : h.elements) {
    if (e.name == "face" && !have_vertex) return Error{name + ": the face element comes before the vertex element"};
    have_vertex = have_vertex || e.name == "vertex";
    if (Status s = ReadElement(e, &body, name, &mesh)) return *s;
  }
  if (!have_vertex) return Error{name + ": no vertex element"};
  if (!body.AtEnd()) return Error{name + ": " + std::to_string(body.remaining()) + " bytes after the last element"};
  return mesh;
}

}  // namespace adit::mapping
