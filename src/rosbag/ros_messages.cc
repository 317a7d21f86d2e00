#include "rosbag/ros_messages.h"

#include "io/byte_io.h"

namespace adit {
namespace {

constexpr std::size_t kCovarianceValues = 36;  // float64[36] of PoseWithCovariance, TwistWithCovariance
constexpr std::size_t kMinTransformBytes = 4 + 8 + 4 + 4 + 7 * 8;  // seq stamp "" "" translation rotation

// Reads fields in order and remembers the first that does not fit.
class MessageReader {
 public:
  explicit MessageReader(std::string_view bytes) : r_(bytes) {}

  void U32(std::uint32_t* v) { ok_ = ok_ && r_.U32(v); }
  void F32(float* v) { ok_ = ok_ && r_.F32(v); }
  void F64(double* v) { ok_ = ok_ && r_.F64(v); }
  void Skip(std::size_t bytes) {
    std::string_view unused;
    ok_ = ok_ && r_.Bytes(bytes, &unused);
  }
  void String(std::string* s) {
    std::uint32_t length = 0;
    std::string_view bytes;
    U32(&length);
    ok_ = ok_ && r_.Bytes(length, &bytes);
    if (ok_) s->assign(bytes);
  }
  void Header(RosHeader* h) {
    U32(&h->seq);
    U32(&h->stamp.sec);
    U32(&h->stamp.nsec);
    String(&h->frame_id);
  }
  void Quaternion(RosQuaternion* q) {
    F64(&q->x);
    F64(&q->y);
    F64(&q->z);
    F64(&q->w);
  }
  // A uint32 count of elements of `element_bytes` each: checked against what is left.
  std::uint32_t Count(std::size_t element_bytes) {
    std::uint32_t count = 0;
    U32(&count);
    if (ok_ && count > r_.remaining() / element_bytes) ok_ = false;
    return ok_ ? count : 0;
  }

  // Why the message does not decode, or nullopt if it fits and is used up.
  std::optional<std::string> Finish(const char* type) const {
    if (!ok_) return std::string("does not decode as ") + type + " (a field runs past the end)";
    if (r_.remaining() != 0) {
      return std::string("does not decode as ") + type + " (" + std::to_string(r_.remaining()) + " bytes left over)";
    }
    return std::nullopt;
  }

 private:
  ByteReader r_;
  bool ok_ = true;
};

}  // namespace

std::optional<std::string> DecodeLaserScan(std::string_view bytes, RosLaserScan* scan) {
  MessageReader m(bytes);
  m.Header(&scan->header);
  for (float* f : {&scan->angle_min, &scan->angle_max, &scan->angle_increment, &scan->time_increment,
                   &scan->scan_time, &scan->range_min, &scan->range_max}) {
    m.F32(f);
  }
  scan->ranges.resize(m.Count(4));
  for (float& r : scan->ranges) m.F32(&r);
  m.Skip(4 * static_cast<std::size_t>(m.Count(4)));  // intensities
  return m.Finish(kRosLaserScanType);
}

std::optional<std::string> DecodeOdometry(std::string_view bytes, RosOdometry* odometry) {
  MessageReader m(bytes);
  m.Header(&odometry->header);
  m.String(&odometry->child_frame_id);
  for (double& p : odometry->position) m.F64(&p);
  m.Quaternion(&odometry->orientation);
  m.Skip(8 * kCovarianceValues);        // pose covariance
  m.Skip(8 * (6 + kCovarianceValues));  // twist and its covariance
  return m.Finish(kRosOdometryType);
}

std::optional<std::string> DecodeTfMessage(std::string_view bytes, std::vector<RosTransform>* transforms) {
  MessageReader m(bytes);
  transforms->resize(m.Count(kMinTransformBytes));
  for (RosTransform& t : *transforms) {
    m.Header(&t.header);
    m.String(&t.child_frame_id);
    for (double& v : t.translation) m.F64(&v);
    m.Quaternion(&t.rotation);
  }
  return m.Finish(kRosTfMessageType);
}

}  // namespace adit
