// An initial guess for pose graphs without good initial poses (SE-Sync's manhattan and CSAIL
// files have no VERTEX lines; odometry chains drift): chordal relaxation of the rotations,
// then the translations by linear least squares. After Martinec and Pajdla (CVPR 2007) and
// Carlone, Tron, Daniilidis, Dellaert, "Initialization techniques for 3D SLAM: a survey on
// rotation estimation and its use in pose graph optimization" (ICRA 2015), sec. III-B and IV.
//
// Steps:
//   1. Rotations: each vertex's rotation R_v = [c -s; s c] is relaxed to the free vector
//      u_v = (c, s); an edge's rotation constraint R_b = R_a R_z is then linear,
//      u_b = R_z u_a, weighted by kappa = Omega_yaw_yaw. Vertex 0 keeps its yaw. One sparse
//      linear least-squares solve (2x2 blocks, CHOLMOD).
//   2. Project: yaw_v = atan2(s_v, c_v) (the nearest rotation to u_v).
//   3. Translations: with the yaws fixed, the edge residual R_z^T (R_a^T (t_b - t_a) - t_z)
//      is linear in the t's; weighted by the translational block Omega_xy; vertex 0 keeps its
//      position. A second sparse linear least-squares solve.
// No iteration, no tuning: the result depends only on the graph.
#pragma once

#include "base/error.h"
#include "slam/pose_graph.h"

namespace adit::slam {

// The graph with chordal-initialised poses (has_initial_poses = true). Errors: fewer than two
// vertices, a disconnected graph, a degenerate system.
Outcome<PoseGraph> ChordalInitialize(const PoseGraph& graph);

}  // namespace adit::slam
