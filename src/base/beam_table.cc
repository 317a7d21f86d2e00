#include "base/beam_table.h"

#include <cmath>

namespace adit {

const BeamTable& BeamCosSin(double angle_min_rad, double angle_increment_rad, std::size_t beams) {
  thread_local std::vector<BeamTable> tables;
  for (const BeamTable& t : tables) {
    if (t.angle_min_rad == angle_min_rad && t.angle_increment_rad == angle_increment_rad && t.beams == beams) return t;
  }
  if (tables.size() >= 8) tables.erase(tables.begin());  // bounded: a vehicle has a handful of lasers
  BeamTable t{angle_min_rad, angle_increment_rad, beams, {}, {}};
  t.cos_a.reserve(beams);
  t.sin_a.reserve(beams);
  for (std::size_t i = 0; i < beams; ++i) {
    const double a = angle_min_rad + static_cast<double>(i) * angle_increment_rad;
    t.cos_a.push_back(std::cos(a));
    t.sin_a.push_back(std::sin(a));
  }
  tables.push_back(std::move(t));
  return tables.back();
}

}  // namespace adit
