// A small PLY reader (G. Turk, "The PLY polygon file format", 1994; as written by
// CloudCompare, MeshLab and src/mapping): enough to draw a cloud or a mesh.
//   - formats ascii, binary_little_endian and binary_big_endian 1.0;
//   - the "vertex" element's x, y, z (any scalar type); its other properties are skipped;
//   - the "face" element's vertex_indices (or vertex_index) list; polygons are split into
//     a fan of triangles; other elements and properties are skipped by their declared size.
// Every count is checked against the bytes left before anything is reserved, so a header
// that claims 2^60 vertices is an error, not an allocation. Errors: "NAME: why" (header
// line numbers, element and index where the body is short or malformed).
#pragma once

#include <string>
#include <string_view>

#include "base/error.h"
#include "render/scene.h"

namespace adit::render {

struct PlyModel {
  TriangleMesh mesh;  // vertices always; triangles empty for a point cloud
};

Outcome<PlyModel> ParsePly(std::string_view bytes, const std::string& name);

}  // namespace adit::render
