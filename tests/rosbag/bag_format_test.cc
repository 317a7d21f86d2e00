// The bag record parser (rosbag/bag_format.h) against librosbag_storage as the oracle:
// bags written by rosbag with each chunk compression (none, bz2, lz4), and the Intel
// fixture, give the same messages, byte for byte, with the same topics, types, md5sums and
// receive times (compared in (time, topic, bytes) order: rosbag orders messages of equal
// receive time by its own index, the parser by file position); a bag without its index
// still reads; not-a-bag, other versions and cuts are errors.
#include <catch2/catch.hpp>

#include <unistd.h>

#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/LaserScan.h>
#include <std_msgs/String.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <tuple>
#include <string>
#include <vector>

#include "io/byte_io.h"
#include "io/file.h"
#include "rosbag/bag_format.h"

namespace adit {
namespace {

std::string Fixture(const std::string& name) { return std::string(ADIT_SOURCE_DIR) + "/fixtures/logs/" + name; }

// Unique per process: ctest runs test cases of several builds at once.
std::string TempPath(const std::string& name) {
  const std::string file = "adit_bag_format_test_" + std::to_string(::getpid()) + "_" + name;
  return (std::filesystem::temp_directory_path() / file).string();
}

struct OracleMessage {
  std::string topic;
  std::string type;
  std::string md5sum;
  BagTime receive_time;
  std::string data;

  bool operator<(const OracleMessage& o) const {
    return std::tie(receive_time.sec, receive_time.nsec, topic, data) <
           std::tie(o.receive_time.sec, o.receive_time.nsec, o.topic, o.data);
  }
};

// What librosbag_storage reads, in its order (receive time, then file order).
std::vector<OracleMessage> ReadWithRosbag(const std::string& path) {
  rosbag::Bag bag(path, rosbag::bagmode::Read);
  std::vector<OracleMessage> messages;
  for (const rosbag::MessageInstance& m : rosbag::View(bag)) {
    std::string data(m.size(), '\0');
    ros::serialization::OStream out(reinterpret_cast<std::uint8_t*>(data.data()), m.size());
    m.write(out);
    messages.push_back({m.getTopic(), m.getDataType(), m.getMD5Sum(), {m.getTime().sec, m.getTime().nsec}, data});
  }
  std::sort(messages.begin(), messages.end());
  return messages;
}

void CheckSameAsRosbag(const std::string& path) {
  const std::string bytes = ReadFile(path).value();
  Outcome<BagRecords> bag = ParseBagRecords(bytes, path);
  INFO((bag.ok() ? std::string() : bag.error().message));
  REQUIRE(bag.ok());
  const std::vector<OracleMessage> oracle = ReadWithRosbag(path);
  std::vector<OracleMessage> parsed;
  for (const BagMessage& m : bag.value().messages) {
    const BagConnection& c = bag.value().connections.at(m.connection);
    parsed.push_back({c.topic, c.type, c.md5sum, m.receive_time, std::string(m.data)});
  }
  std::sort(parsed.begin(), parsed.end());
  REQUIRE(parsed.size() == oracle.size());
  for (std::size_t i = 0; i < oracle.size(); ++i) {
    INFO("message " << i);
    CHECK(parsed[i].topic == oracle[i].topic);
    CHECK(parsed[i].type == oracle[i].type);
    CHECK(parsed[i].md5sum == oracle[i].md5sum);
    CHECK(parsed[i].receive_time.sec == oracle[i].receive_time.sec);
    CHECK(parsed[i].receive_time.nsec == oracle[i].receive_time.nsec);
    CHECK(parsed[i].data == oracle[i].data);
  }
}

std::string WriteBag(const std::string& name, rosbag::compression::CompressionType compression) {
  const std::string path = TempPath(name);
  rosbag::Bag bag(path, rosbag::bagmode::Write);
  bag.setCompression(compression);
  bag.setChunkThreshold(2000);  // several chunks
  for (int i = 0; i < 40; ++i) {
    sensor_msgs::LaserScan scan;
    scan.header.stamp = ros::Time(100 + i, 0);
    scan.ranges.assign(20 + i, 1.0f + static_cast<float>(i));
    bag.write("/scan", ros::Time(100 + i, 0), scan);
    std_msgs::String text;
    text.data = "message " + std::to_string(i);
    bag.write("/chatter", ros::Time(100 + i, 500), text);
  }
  bag.close();
  return path;
}

TEST_CASE("bags with each chunk compression read as rosbag reads them", "[bag_format]") {
  for (const auto& [name, compression] :
       {std::pair{"none.bag", rosbag::compression::Uncompressed}, std::pair{"bz2.bag", rosbag::compression::BZ2},
        std::pair{"lz4.bag", rosbag::compression::LZ4}}) {
    INFO(name);
    const std::string path = WriteBag(name, compression);
    CheckSameAsRosbag(path);
    std::remove(path.c_str());
  }
}

TEST_CASE("the Intel fixture reads as rosbag reads it", "[bag_format][fixture]") {
  CheckSameAsRosbag(Fixture("intel-first60s.bag"));
}

// The bag header's index_pos: where the connection and chunk-info records begin.
std::uint64_t IndexPos(const std::string& bytes) {
  ByteReader r(std::string_view(bytes).substr(13));
  std::uint32_t header_length = 0;
  std::string_view header;
  REQUIRE(r.U32(&header_length));
  REQUIRE(r.Bytes(header_length, &header));
  const std::size_t at = header.find("index_pos=");
  REQUIRE(at != std::string_view::npos);
  std::uint64_t index_pos = 0;
  REQUIRE(ByteReader(header.substr(at + 10, 8)).U64(&index_pos));
  return index_pos;
}

TEST_CASE("a bag without its index still reads", "[bag_format][fixture]") {
  const std::string bytes = ReadFile(Fixture("intel-first60s.bag")).value();
  const std::uint64_t index_pos = IndexPos(bytes);
  REQUIRE(index_pos < bytes.size());
  Outcome<BagRecords> whole = ParseBagRecords(bytes, "whole.bag");
  Outcome<BagRecords> unindexed = ParseBagRecords(bytes.substr(0, index_pos), "unindexed.bag");
  REQUIRE(whole.ok());
  REQUIRE(unindexed.ok());
  CHECK(unindexed.value().messages.size() == 1503);
  CHECK(unindexed.value().connections.size() == whole.value().connections.size());
}

TEST_CASE("not a bag, another version, and cuts are errors", "[bag_format]") {
  CHECK(ParseBagRecords("", "e.bag").error().message == "e.bag: not a ROS bag (it does not start with \"#ROSBAG V2.0\")");
  CHECK(ParseBagRecords("#ROSBAG V1.2\n", "old.bag").error().message == "old.bag: a bag of another version than 2.0");
  const std::string bytes = ReadFile(Fixture("intel-first60s.bag")).value();
  for (std::size_t cut : {std::size_t{14}, std::size_t{4000}, bytes.size() / 2, bytes.size() - 1}) {
    Outcome<BagRecords> bag = ParseBagRecords(bytes.substr(0, cut), "cut.bag");
    REQUIRE_FALSE(bag.ok());
    CHECK(bag.error().message.find("cut short: the bag ends inside a record") != std::string::npos);
  }
}

}  // namespace
}  // namespace adit
