// The volume of the mapped voids and the profiles along the route (docs/mapping.md).
//
// Volume from the cross-sections, not the voxels: consecutive sections i, i+1 bound a slab of
// volume (A_i + A_{i+1}) / 2 * |c_{i+1} - c_i|, with c the sections' centroids -- Pappus'
// centroid theorem: a plane figure moved along a path normal to it sweeps its area times the
// path of its centroid, so a bend counts the drift's length along its middle, not along the
// vehicle's (off-centre) track. Why not voxels: a voxel map's volume is off by half a voxel
// over the whole surface (7 % for 0.1 m voxels in a 4 x 2.2 m drift), and it counts only
// what free-space rays crossed; the sections' polygons are exact to the laser's noise.
//   1. A slab whose sections are farther apart than ring_gap_max_m (a dropout) is not
//      integrated: its length is reported as a gap, nothing is filled in.
//   2. A drift driven twice must count once: a slab whose centroid midpoint falls in a plan
//      cell (revisit_cell_m), or one of its 8 neighbours, last integrated more than
//      revisit_sections slabs ago, or by a slab travelling the other way (the vehicle turned
//      round), is a revisit and is skipped (the centroid is a property of the drift, not of where the
//      vehicle drove in it, so both passes land in the same cells).
//   3. Where a section looks down a junction its area is the area the laser saw; the volume
//      swept there is not the junction's (docs/mapping.md, misses).
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "mapping/cross_section.h"
#include "mapping/mapping_params.h"

namespace adit::mapping {

struct VoidVolume {
  double volume_m3 = 0.0;
  double integrated_m = 0.0;   // centroid path length of the slabs counted
  double revisit_m = 0.0;      // slabs skipped as revisits
  double gap_m = 0.0;          // slabs skipped as dropouts
  std::int64_t slabs = 0;      // counted
};

VoidVolume ComputeVoidVolume(const std::vector<CrossSection>& sections, const SectionMeshParams& mesh,
                             const ProductParams& products);

// One row of sections.csv.
struct SectionProfile {
  double distance_m = 0.0;  // route distance of the section's scan
  double width_m = 0.0;
  double height_m = 0.0;
  double area_m2 = 0.0;
  Eigen::Vector3d centroid_m = Eigen::Vector3d::Zero();
};

// The section nearest each multiple of step_m of route distance (within step_m / 2; ties to
// the earlier), for sections with an area.
std::vector<SectionProfile> SectionProfiles(const std::vector<CrossSection>& sections, double step_m);

// One row of elevation.csv: the vehicle's base (on the floor) along the route.
struct ElevationSample {
  double distance_m = 0.0;
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();
  double grade_pct = 0.0;  // rise over plan run since the previous sample, percent
};

// "distance_m,width_m,height_m,area_m2,x_m,y_m,z_m" and one line per profile; numbers in
// shortest round-trip form (io/json_writer.h), so the bytes are the same everywhere.
std::string SectionsCsv(const std::vector<SectionProfile>& profiles);
// "distance_m,x_m,y_m,z_m,grade_pct" and one line per sample.
std::string ElevationCsv(const std::vector<ElevationSample>& samples);

}  // namespace adit::mapping
