// What an importer of a foreign log (CARMEN text, ROS 1 bag) hands back: the sensor table,
// the frames in time order, and counts that say what was kept, skipped and repaired, so a
// caller can report how faithful the import was (docs/import.md lists them per log).
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "base/frame.h"

namespace adit {

// Where the frames' times came from.
enum class TimeSource : std::uint8_t {
  kRecorded = 1,   // the log's own timestamps (CARMEN ipc_timestamp, ROS header.stamp)
  kLineOrder = 2,  // the log's clock was unusable: time_us = 1-based line number * 1000
};

const char* TimeSourceName(TimeSource source);

struct ImportStats {
  std::int64_t lines = 0;     // text lines read (CARMEN) or messages read (bag)
  std::int64_t scans = 0;     // LaserScan frames produced
  std::int64_t odometry = 0;  // Odometry frames produced
  // Lines or messages not turned into frames, keyed by what they were: the CARMEN message
  // word ("PARAM", "NEFF"), "#" for comments, "(blank)" for empty lines; for bags the
  // topic name. A std::map so that printing it is in a fixed order.
  std::map<std::string, std::int64_t> skipped;
  // Frames whose time is not their own recorded timestamp: CARMEN lines whose ipc_timestamp
  // was invalid or out of line order and was replaced (docs/import.md, "Time"), every frame
  // when time_source is kLineOrder, and bag messages whose header.stamp was zero (unset) and
  // were given the bag's receive time instead.
  std::int64_t time_repairs = 0;
  TimeSource time_source = TimeSource::kRecorded;
};

struct ImportedLog {
  SensorTable sensors;
  std::vector<Frame> frames;  // sorted by time_us (stable); each passes CheckFrame
  ImportStats stats;
};

// Sorts frames by time_us, keeping the order of equal times (a stable sort), so that every
// sensor's stream is in time order and so is the whole. Sorts indices and moves each frame
// once: cheaper than sorting the frames, whose scans own their ranges.
void SortFramesByTime(std::vector<Frame>* frames);

}  // namespace adit
