// libFuzzer target for the PLY reader (mapping/ply.h). Bytes go through ParsePly.
// Invariants, not just "no crash":
//   - an Error's message starts with the file's name "fuzz.ply:";
//   - otherwise every vertex is finite and every face names three vertices in range, and a
//     mesh (or cloud) that the writer takes writes bytes that read back to the same
//     vertices and faces and write the same bytes again.
// Run: ./fuzz/ply_fuzz -max_total_time=60 fuzz/corpus/ply
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>

#include "mapping/ply.h"

namespace {

constexpr const char* kName = "fuzz.ply";

[[noreturn]] void Fail(const std::string& why) {
  std::fprintf(stderr, "ply_fuzz: invariant broken: %s\n", why.c_str());
  std::abort();
}

void CheckRoundTrip(const adit::mapping::TriangleMesh& mesh) {
  const bool is_mesh = !mesh.faces.empty();
  adit::Outcome<std::string> bytes =
      is_mesh ? adit::mapping::MeshPlyBytes(mesh) : adit::mapping::CloudPlyBytes(adit::mapping::PointCloud3{mesh.vertices_m});
  if (!bytes.ok()) return;  // an empty cloud, or doubles beyond float range: refused by name
  adit::Outcome<adit::mapping::TriangleMesh> back = adit::mapping::ParsePly(bytes.value(), kName);
  if (!back.ok()) Fail("written bytes do not read back: " + back.error().message);
  if (back.value().faces != mesh.faces) Fail("faces changed in a round trip");
  if (back.value().vertices_m.size() != mesh.vertices_m.size()) Fail("vertex count changed in a round trip");
  adit::Outcome<std::string> again = is_mesh ? adit::mapping::MeshPlyBytes(back.value())
                                             : adit::mapping::CloudPlyBytes(adit::mapping::PointCloud3{back.value().vertices_m});
  if (!again.ok() || again.value() != bytes.value()) Fail("write(read(write(x))) != write(x)");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  adit::Outcome<adit::mapping::TriangleMesh> mesh = adit::mapping::ParsePly(bytes, kName);
  if (!mesh.ok()) {
    if (mesh.error().message.rfind(std::string(kName) + ":", 0) != 0) Fail("error does not name the file: " + mesh.error().message);
    return 0;
  }
  const adit::mapping::TriangleMesh& m = mesh.value();
  for (const Eigen::Vector3d& v : m.vertices_m) {
    if (!v.allFinite()) Fail("a non-finite vertex was accepted");
  }
  for (const auto& f : m.faces) {
    for (std::uint32_t i : f) {
      if (i >= m.vertices_m.size()) Fail("a face index out of range was accepted");
    }
  }
  CheckRoundTrip(m);
  return 0;
}
