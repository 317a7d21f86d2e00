// Cameras for the 3-D views: a pinhole (eye, target, up, vertical field of view), given
// explicitly or named and computed from the model's bounding box so that the whole box fits
// the picture:
//   iso    from above the (-x, -y) corner, 35 deg down: the overall shape
//   top    straight down, +y up in the picture: a plan
//   side   level, across the longer horizontal axis: the elevation profile
//   along  from one end of the longer horizontal axis, looking down it: a view down the
//          drift. With the model's points, the eye is at two-thirds of the height and the
//          middle of the width of the points in the first 5 % of the length, and the target
//          the middle of those in the last 5 %, so a drift on a grade is followed; without
//          them, the box's two-thirds height.
// The matrices are OpenGL's (column-major, right-handed, camera looking down -z).
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "base/error.h"
#include "render/scene.h"

namespace adit::render {

struct Camera {
  Eigen::Vector3f eye = Eigen::Vector3f(0, -10, 5);
  Eigen::Vector3f target = Eigen::Vector3f::Zero();
  Eigen::Vector3f up = Eigen::Vector3f::UnitZ();
  float fov_y_deg = 40.0f;
};

// "iso", "top", "side", "along", in that order.
const std::vector<std::string>& CameraNames();

// The named camera for a model with `bounds` drawn at width/height `aspect`; an error naming
// the known cameras when `name` is not one of them.
// `points` (may be null) refine "along".
Outcome<Camera> NamedCamera(const std::string& name, const Bounds& bounds, float aspect,
                            const Points3f* points = nullptr);

// An error when the camera is unusable: non-finite, eye on the target, up along the view
// direction, field of view outside (1, 170) deg.
Status CheckCamera(const Camera& camera);

// World to camera (gluLookAt).
Eigen::Matrix4f ViewMatrix(const Camera& camera);

// Camera to clip (gluPerspective).
Eigen::Matrix4f ProjectionMatrix(float fov_y_deg, float aspect, float near_m, float far_m);

// Depth along the view direction of the box, clamped so near > 0: what the projection and
// the depth shading use.
struct DepthRange {
  float near_m = 0.1f;
  float far_m = 100.0f;
};
DepthRange DepthRangeOf(const Camera& camera, const Bounds& bounds);

}  // namespace adit::render
