// Smoothing a lattice path before it is followed. A* on the (x, y, theta) lattice turns by
// whole heading bins (11.25 deg at 32 headings) and rounds each move to 0.1 m cells, so a
// lateral shift of a few centimetres comes out as a turn out and a turn back; the PD
// follower tracks that wiggle faithfully and arrives at a narrow mouth 3 deg askew, which is
// the difference between passing a 1.5 m passage with a 1.2 m vehicle and touching its
// corner. A centred moving average over +-half_window points (the window shrinks toward the
// ends, so the first point -- the vehicle -- and the last stay put) keeps the path's course
// and removes the wiggle; at 0.3 m moves and half_window 2 it moves a straight path not at all
// and a real bend's apex by a few centimetres, well inside the clearance A* keeps
// (plan/astar.h step 2).
#pragma once

#include <vector>

#include "base/pose2.h"

namespace adit::nav {

// The smoothed path: point i is the mean of points i-w .. i+w, w = min(half_window, i, n-1-i).
std::vector<Point2> SmoothPath(const std::vector<Point2>& path, int half_window);

}  // namespace adit::nav
