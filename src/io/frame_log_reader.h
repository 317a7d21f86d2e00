// Reads a frame log and validates everything: magic, version, header CRC, record lengths
// within bounds, record CRC-32C, payload layout, finite numbers, beam counts, per-stream
// time order. The first problem stops the reading and is reported with the record number
// and byte offset; every frame before it is still delivered. A log cut short (a power cut
// while writing) ends in an incomplete record: that is reported as a truncated tail with
// the number of bytes dropped, and every complete record before it is recovered.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "base/error.h"
#include "base/frame.h"
#include "io/frame_validate.h"

namespace adit {

class FrameLogReader {
 public:
  // Parses the header of `bytes`. `name` (the file name) prefixes every message.
  static Outcome<FrameLogReader> Open(std::string bytes, std::string name);

  const SensorTable& sensors() const { return sensors_; }

  // Reads the next frame into *frame. Returns false at the end of the log or at the first
  // problem; error() then says which.
  bool Next(Frame* frame);

  // The first problem met, if any (corruption or a truncated tail).
  const std::optional<Error>& error() const { return error_; }
  // True if the problem is an incomplete last record, i.e. the log was cut short.
  bool truncated() const { return truncated_; }
  // Bytes after the last good record that were not turned into frames.
  std::size_t bytes_dropped() const { return bytes_dropped_; }
  std::int64_t records_read() const { return records_read_; }
  std::size_t size_bytes() const { return bytes_.size(); }
  // Bytes consumed so far: the header and every record read (for progress).
  std::size_t bytes_consumed() const { return pos_; }

 private:
  FrameLogReader(std::string bytes, std::string name) : bytes_(std::move(bytes)), name_(std::move(name)) {}
  bool Fail(std::size_t offset, const std::string& why, bool truncated);

  std::string bytes_;
  std::string name_;
  SensorTable sensors_;
  std::size_t pos_ = 0;
  std::int64_t records_read_ = 0;
  TimeOrderCheck time_order_;
  std::optional<Error> error_;
  bool truncated_ = false;
  std::size_t bytes_dropped_ = 0;
};

// A whole log in memory.
struct FrameLogContents {
  SensorTable sensors;
  std::vector<Frame> frames;
  std::optional<Error> error;  // nullopt: the log is whole and valid
  bool truncated = false;
  std::size_t bytes_dropped = 0;
};

// Reads all of `bytes`; a bad header is an Error, a bad record ends `frames` early.
Outcome<FrameLogContents> ReadFrameLog(std::string bytes, const std::string& name);
Outcome<FrameLogContents> ReadFrameLogFile(const std::string& path);

}  // namespace adit
