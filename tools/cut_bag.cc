// cut_bag: writes the first SECONDS of a ROS 1 bag to a new bag, to make small real test
// fixtures (fixtures/logs/SOURCES.md gives the commands that made ours).
//
//   cut_bag IN.bag OUT.bag SECONDS
//
// Copies, byte for byte and with their connection headers, every message received within
// SECONDS of the bag's first message, and every /tf_static message whenever it was
// received (it is latched: a cut without it would lose the sensor mounts). Chunks are
// BZ2-compressed, as in the bags of shared/data. Exit status 0 on success, 1 on any error.
#include <rosbag/bag.h>
#include <rosbag/view.h>

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

namespace {

int CutBag(const std::string& in_path, const std::string& out_path, double seconds) {
  rosbag::Bag in;
  in.open(in_path, rosbag::bagmode::Read);
  rosbag::View all(in);
  const ros::Time end = all.getBeginTime() + ros::Duration(seconds);
  rosbag::Bag out;
  out.open(out_path, rosbag::bagmode::Write);
  out.setCompression(rosbag::compression::BZ2);
  long copied = 0;
  for (const rosbag::MessageInstance& m : all) {
    if (m.getTime() > end && m.getTopic() != "/tf_static") continue;
    out.write(m.getTopic(), m.getTime(), m, m.getConnectionHeader());
    ++copied;
  }
  out.close();
  std::printf("%s: %ld messages of %u, %.3f s from %.6f\n", out_path.c_str(), copied, all.size(), seconds,
              all.getBeginTime().toSec());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 4) {
    std::fprintf(stderr, "usage: cut_bag IN.bag OUT.bag SECONDS\n");
    return 1;
  }
  char* end = nullptr;
  const double seconds = std::strtod(argv[3], &end);
  if (end == argv[3] || *end != '\0' || !(seconds > 0.0)) {
    std::fprintf(stderr, "cut_bag: SECONDS must be a positive number, not '%s'\n", argv[3]);
    return 1;
  }
  try {
    return CutBag(argv[1], argv[2], seconds);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "cut_bag: %s\n", e.what());
    return 1;
  }
}
