// 3-D views of a point cloud or a triangle mesh, depth-shaded, drawn off-screen with OSMesa
// (render/osmesa_context.h). Steps:
//   1. Check the model (render/scene.h: empty, non-finite, no faces, bad index) and the
//      camera (a name from render/camera.h or an explicit one).
//   2. Shift everything by the box centre, so float positions keep their precision for maps
//      in large (mine-grid) coordinates.
//   3. Colour each vertex on the CPU: points by height (blue low, sand high), triangles by
//      a headlight (|cos| of the face normal to the eye, flat per face); both times a depth
//      factor from 1 at the nearest corner of the box to 0.3 at the farthest, so near is
//      bright and far is dark without any lighting state in GL.
//   4. Draw with the depth test; read the picture back.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "base/error.h"
#include "render/camera.h"
#include "render/osmesa_context.h"
#include "render/rgb_image.h"
#include "render/scene.h"

namespace adit::render {

constexpr Rgb kViewBackground{18, 20, 26};

struct ViewParams {
  int width_px = 1280;
  int height_px = 720;
  std::string camera_name = "iso";     // used when camera is empty
  std::optional<Camera> camera;        // explicit: eye, target, up, fov
  float point_size_px = 1.0f;
};

// What a view drew, and with which camera (for captions and figures).
struct View {
  RgbImage image;
  Camera camera;
  Bounds bounds;
  std::string renderer;  // GL_RENDERER
};

Outcome<View> RenderCloudView(const Points3f& points, const ViewParams& params);
Outcome<View> RenderMeshView(const TriangleMesh& mesh, const ViewParams& params);

// Step 3 on its own, for tests: the colours RenderCloudView gives each point, 3 bytes each.
std::vector<std::uint8_t> CloudColours(const Points3f& points, const Bounds& bounds, const Camera& camera);

}  // namespace adit::render
