// libFuzzer target for the PLY reader `adit render` uses (render/ply_reader.h). Invariants:
//   - an Error's message starts with "fuzz.ply: " (the file's name);
//   - otherwise every triangle names vertices in range, and the model's bounds (or the
//     clear error for a non-finite vertex / no faces) come out without a crash.
// Run: ./fuzz/render_ply_fuzz -max_total_time=60 fuzz/corpus/render_ply
#include <cstdint>
#include <string>
#include <string_view>

#include "render/ply_reader.h"
#include "render/scene.h"
#include "text_error_checks.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  adit::Outcome<adit::render::PlyModel> model = adit::render::ParsePly(bytes, "fuzz.ply");
  if (!model.ok()) {
    if (model.error().message.rfind("fuzz.ply:", 0) != 0) {
      adit::fuzz::Fail("render_ply_fuzz", "error without the name: " + model.error().message);
    }
    return 0;
  }
  const adit::render::TriangleMesh& mesh = model.value().mesh;
  for (const auto& t : mesh.triangles) {
    for (std::uint32_t i : t) {
      if (i >= mesh.vertices.size()) adit::fuzz::Fail("render_ply_fuzz", "a triangle names a vertex out of range");
    }
  }
  if (mesh.triangles.empty()) {
    (void)adit::render::CloudBounds(mesh.vertices, "fuzz");
  } else {
    if (!adit::render::MeshBounds(mesh, "fuzz").ok() && mesh.vertices.empty()) {
      adit::fuzz::Fail("render_ply_fuzz", "faces without vertices passed the reader");
    }
  }
  return 0;
}
