#include "render/osmesa_context.h"

#include <GL/gl.h>
#include <GL/osmesa.h>

#include <algorithm>
#include <string>

namespace adit::render {
namespace {

// glDrawArrays takes a GLsizei count; draw in chunks well under its limit.
constexpr std::size_t kChunkVertices = 1u << 24;

}  // namespace

Outcome<std::unique_ptr<OsmesaContext>> OsmesaContext::Create(int width_px, int height_px) {
  if (width_px < 1 || height_px < 1 || width_px > 8192 || height_px > 8192) {
    return Error{"osmesa: picture size " + std::to_string(width_px) + " x " + std::to_string(height_px) +
                 " is not within 1 x 1 .. 8192 x 8192"};
  }
  // RGBA, a 24-bit depth buffer, no stencil or accumulation buffer, no shared lists.
  OSMesaContext context = OSMesaCreateContextExt(OSMESA_RGBA, 24, 0, 0, nullptr);
  if (context == nullptr) return Error{"osmesa: cannot create an off-screen context (is libosmesa6 installed?)"};
  std::unique_ptr<OsmesaContext> out(new OsmesaContext(context, width_px, height_px));
  if (Status s = out->MakeCurrent()) return *s;
  return out;
}

OsmesaContext::OsmesaContext(osmesa_context* context, int width_px, int height_px)
    : context_(context), width_px_(width_px), height_px_(height_px),
      rgba_(static_cast<std::size_t>(width_px) * height_px * 4) {}

OsmesaContext::~OsmesaContext() {
  if (context_ != nullptr) OSMesaDestroyContext(context_);
}

Status OsmesaContext::MakeCurrent() {
  if (!OSMesaMakeCurrent(context_, rgba_.data(), GL_UNSIGNED_BYTE, width_px_, height_px_)) {
    return Error{"osmesa: cannot make the context current at " + std::to_string(width_px_) + " x " +
                 std::to_string(height_px_)};
  }
  return std::nullopt;
}

std::string OsmesaContext::RendererName() {
  if (MakeCurrent()) return "unknown";
  const GLubyte* name = glGetString(GL_RENDERER);
  return name == nullptr ? "unknown" : reinterpret_cast<const char*>(name);
}

Outcome<RgbImage> OsmesaContext::Draw(const Eigen::Matrix4f& projection, const Eigen::Matrix4f& view,
                                      const std::vector<DrawArrays>& draws, Rgb background) {
  if (Status s = MakeCurrent()) return *s;
  glViewport(0, 0, width_px_, height_px_);
  glDisable(GL_LIGHTING);
  glDisable(GL_DITHER);  // dithering would add a pattern to the depth shading
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glShadeModel(GL_SMOOTH);
  glClearColor(background.r / 255.0f, background.g / 255.0f, background.b / 255.0f, 1.0f);
  glClearDepth(1.0);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glMatrixMode(GL_PROJECTION);
  glLoadMatrixf(projection.data());
  glMatrixMode(GL_MODELVIEW);
  glLoadMatrixf(view.data());
  glEnableClientState(GL_VERTEX_ARRAY);
  glEnableClientState(GL_COLOR_ARRAY);
  for (const DrawArrays& draw : draws) {
    if (draw.xyz == nullptr || draw.rgb == nullptr || draw.xyz->size() / 3 != draw.rgb->size() / 3) {
      return Error{"osmesa: a draw has mismatched position and colour arrays"};
    }
    const std::size_t vertices = draw.xyz->size() / 3;
    const std::size_t per = draw.primitive == Primitive::kTriangles ? 3 : 1;
    const GLenum mode = draw.primitive == Primitive::kTriangles ? GL_TRIANGLES : GL_POINTS;
    glPointSize(std::max(1.0f, draw.point_size_px));
    const std::size_t chunk = kChunkVertices / per * per;  // whole triangles per chunk
    for (std::size_t first = 0; first < vertices; first += chunk) {
      const std::size_t count = std::min(chunk, vertices - first) / per * per;
      glVertexPointer(3, GL_FLOAT, 0, draw.xyz->data() + 3 * first);
      glColorPointer(3, GL_UNSIGNED_BYTE, 0, draw.rgb->data() + 3 * first);
      glDrawArrays(mode, 0, static_cast<GLsizei>(count));
    }
  }
  glDisableClientState(GL_COLOR_ARRAY);
  glDisableClientState(GL_VERTEX_ARRAY);
  glFinish();
  if (const GLenum error = glGetError(); error != GL_NO_ERROR) {
    return Error{"osmesa: OpenGL error " + std::to_string(error) + " while drawing"};
  }
  // OSMesa's rows run from the bottom (OSMESA_Y_UP); pictures here run from the top.
  RgbImage image(width_px_, height_px_, background);
  for (int y = 0; y < height_px_; ++y) {
    const std::uint8_t* src = rgba_.data() + static_cast<std::size_t>(height_px_ - 1 - y) * width_px_ * 4;
    std::uint8_t* dst = image.rgb.data() + image.Offset(0, y);
    for (int x = 0; x < width_px_; ++x) {
      dst[3 * x] = src[4 * x];
      dst[3 * x + 1] = src[4 * x + 1];
      dst[3 * x + 2] = src[4 * x + 2];
    }
  }
  return image;
}

}  // namespace adit::render
