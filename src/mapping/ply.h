// PLY ("Polygon File Format", G. Turk, Stanford 1994; paulbourke.net/dataformats/ply) for
// the point cloud and the mesh, read by CloudCompare, MeshLab, Open3D and PCL.
//
// What adit writes (binary, little-endian, so the bytes are the same on every host):
//   ply
//   format binary_little_endian 1.0
//   comment adit volumetric map: map frame, metres
//   element vertex N
//   property float x
//   property float y
//   property float z
//   element face M                          (meshes only)
//   property list uchar uint vertex_indices (meshes only: 3, then three vertex indices)
//   end_header
// then N vertices of three little-endian IEEE-754 floats and M faces of one byte (3) and
// three little-endian uint32. Floats hold a mine map to 0.06 mm at 1 km from the origin,
// half the size of doubles; every reader above takes them.
//
// What the reader takes (for tests and round trips, and anything a user brings): format
// ascii 1.0 or binary_little_endian 1.0 (big-endian is refused by name); any elements, with
// scalar properties of the PLY types (char uchar short ushort int uint float double and the
// int8 .. float64 aliases) and list properties; the vertex element must have x, y and z;
// a face element's vertex_indices (or vertex_index) list must hold triangles. Every count
// is checked against the bytes left before anything is allocated, every coordinate must be
// finite and every index must name a vertex: errors are "NAME: where: why", never a crash.
#pragma once

#include <string>
#include <string_view>

#include "base/error.h"
#include "mapping/mesh_types.h"

namespace adit::mapping {

// PLY bytes of a cloud. Errors: an empty cloud, a non-finite point or one beyond float range.
Outcome<std::string> CloudPlyBytes(const PointCloud3& cloud);

// PLY bytes of a mesh. Errors: no vertices, no faces, a non-finite vertex, an index that
// names no vertex.
Outcome<std::string> MeshPlyBytes(const TriangleMesh& mesh);

// The vertices and triangles of a PLY file (faces empty for a cloud).
Outcome<TriangleMesh> ParsePly(std::string_view bytes, const std::string& name);

}  // namespace adit::mapping
