// The vehicle's shape and limits, shared by the reflex, the planners and the simulator.
// Defaults after CMU's Groundhog: 1.2 m wide, 1 m tall, about 2 m long, symmetric, steering
// at both ends, so it drives either way.
#pragma once

#include <string>

namespace adit {

struct VehicleParams {
  double width_m = 1.2;             // Groundhog's width
  double length_m = 2.0;            // Groundhog is about 2 m long
  double height_m = 1.0;            // Groundhog's height
  double speed_mps_max = 0.5;       // top speed either way; Groundhog crept at ~0.3 m/s
  double curvature_inv_m_max = 0.8; // tightest turn, 1.25 m radius with both ends steering
  double decel_mps2 = 0.5;          // braking deceleration the reflex may count on
  double latency_s = 0.2;           // command-to-wheels latency the reflex allows for

  template <class V>
  void VisitFields(V& v) {
    v.Field("width_m", width_m, "m", "vehicle width (Groundhog: 1.2 m)");
    v.Field("length_m", length_m, "m", "vehicle length, bumper to bumper (Groundhog: ~2 m)");
    v.Field("height_m", height_m, "m", "vehicle height (Groundhog: 1 m)");
    v.Field("speed_mps_max", speed_mps_max, "m/s", "largest |speed| commanded, either direction");
    v.Field("curvature_inv_m_max", curvature_inv_m_max, "1/m", "largest |curvature| commanded");
    v.Field("decel_mps2", decel_mps2, "m/s^2", "braking deceleration assumed by the stopping envelope");
    v.Field("latency_s", latency_s, "s", "command latency assumed by the stopping envelope");
  }
  bool IsValid(std::string* why) const;
};

}  // namespace adit
