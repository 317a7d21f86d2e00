// An off-screen OpenGL context (Mesa's OSMesa: software rasteriser, no display, no GPU):
// the only file of adit that includes GL/osmesa.h or any GL header. It draws prepared
// arrays -- positions and per-vertex colours computed on the CPU by view_render.cc -- with
// fixed-function OpenGL 1.1 and returns the picture; everything about what to draw and how
// to shade it lives outside, so this stays small and the shading is testable without GL.
//
// OSMesa output depends on Mesa's rasteriser (llvmpipe threads, version): it is a picture,
// not a golden file (docs/render.md).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <vector>

#include "base/error.h"
#include "render/rgb_image.h"

struct osmesa_context;  // GL/osmesa.h's OSMesaContext points to it

namespace adit::render {

enum class Primitive { kPoints, kTriangles };

// Vertex arrays for one draw: xyz is 3 floats per vertex, rgb 3 bytes per vertex.
struct DrawArrays {
  Primitive primitive = Primitive::kPoints;
  const std::vector<float>* xyz = nullptr;          // not owned
  const std::vector<std::uint8_t>* rgb = nullptr;   // not owned
  float point_size_px = 1.0f;
};

class OsmesaContext {
 public:
  // An error when OSMesa cannot create a context of that size (or it exceeds OSMesa's limit).
  static Outcome<std::unique_ptr<OsmesaContext>> Create(int width_px, int height_px);
  ~OsmesaContext();
  OsmesaContext(const OsmesaContext&) = delete;
  OsmesaContext& operator=(const OsmesaContext&) = delete;

  // Clears to `background`, draws with depth test under the given matrices (column-major,
  // OpenGL's conventions) and returns the picture, rows from the top.
  Outcome<RgbImage> Draw(const Eigen::Matrix4f& projection, const Eigen::Matrix4f& view,
                         const std::vector<DrawArrays>& draws, Rgb background);

  // The renderer's name (GL_RENDERER, e.g. "llvmpipe (LLVM 15.0.6, 256 bits)") for figures.
  std::string RendererName();

 private:
  OsmesaContext(osmesa_context* context, int width_px, int height_px);
  Status MakeCurrent();

  osmesa_context* context_ = nullptr;
  int width_px_ = 0;
  int height_px_ = 0;
  std::vector<std::uint8_t> rgba_;  // the colour buffer OSMesa draws into, rows from the bottom
};

}  // namespace adit::render
