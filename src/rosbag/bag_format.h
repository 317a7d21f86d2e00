// The record structure of a ROS 1 bag, format 2.0 (wiki.ros.org/Bags/Format/2.0), read
// from bytes with every length checked: the version line, then records of
//   uint32 header_len, header (fields "name=value", each uint32 len + bytes), uint32
//   data_len, data
// whose `op` field says what they are: bag header (0x03), chunk (0x05, holding connection
// and message records, compressed with none, bz2 or lz4), connection (0x07), message data
// (0x02), index data (0x04) and chunk info (0x06). Chunks are read in file order and the
// index is not used: a bag without its index (a recording stopped between two chunks)
// still reads; one cut inside a record is an error. Knows nothing about message types
// (ros_messages.h does).
#pragma once

#include <cstddef>
#include <cstdint>
#include <deque>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "base/error.h"

namespace adit {

// A chunk may hold at most this much once decompressed (rosbag writes ~768 KiB chunks;
// one message larger than a chunk makes a larger one), and a bag at most kMaxBagBytes in
// all: a damaged or crafted size field fails cleanly instead of exhausting memory.
constexpr std::uint32_t kMaxBagChunkBytes = 256u << 20;
constexpr std::size_t kMaxBagBytes = std::size_t{2} << 30;

struct BagTime {
  std::uint32_t sec = 0;
  std::uint32_t nsec = 0;
};

struct BagConnection {
  std::uint32_t id = 0;
  std::string topic;
  std::string type;    // e.g. "sensor_msgs/LaserScan"
  std::string md5sum;  // of the message definition: says the layout of the bytes
};

struct BagMessage {
  std::uint32_t connection = 0;
  BagTime receive_time;   // when the recorder received it
  std::string_view data;  // the serialized message, inside BagRecords::chunks
};

struct BagRecords {
  std::map<std::uint32_t, BagConnection> connections;  // by id
  std::vector<BagMessage> messages;                    // in file order
  std::deque<std::string> chunks;  // decompressed chunk bytes; a deque so `data` views stay put
};

// Errors are "NAME: byte B: why" for records of the file and "NAME: byte B: in the
// chunk, offset O: why" for records inside the chunk that starts at byte B.
Outcome<BagRecords> ParseBagRecords(std::string_view bytes, const std::string& name);

}  // namespace adit
