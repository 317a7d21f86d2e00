// cos and sin of every beam angle of a 2-D scan geometry (angle_min + i * increment), kept for
// the last few geometries per thread. Every scan of a laser has the same angles, and their
// sincos, redone per scan and per use, was the largest single cost of a closed-loop run after
// the reflex. The same doubles in give the same values out, so whoever reads the table gets
// bit for bit what std::cos and std::sin gave before. Per thread: two cores or simulators in
// two threads share nothing.
#pragma once

#include <cstddef>
#include <vector>

namespace adit {

struct BeamTable {
  double angle_min_rad = 0.0;
  double angle_increment_rad = 0.0;
  std::size_t beams = 0;
  std::vector<double> cos_a;  // cos(angle_min_rad + i * angle_increment_rad)
  std::vector<double> sin_a;
};

// The table of this geometry; valid until the next call on the same thread.
const BeamTable& BeamCosSin(double angle_min_rad, double angle_increment_rad, std::size_t beams);

}  // namespace adit
