// Appends frames to a frame log file, one record at a time. Each record is validated
// (io/frame_validate.h) and flushed to the operating system before Append returns, so a
// crash of the process loses nothing already appended; with sync_each_record the record
// is also on the disk (fdatasync) before Append returns, so a power cut loses at most the
// record in flight. A rejected frame is not written, and the file stays valid. Close (or
// the destructor) flushes whatever is buffered.
#pragma once

#include <cstdio>
#include <memory>
#include <string>

#include "base/error.h"
#include "base/frame.h"
#include "io/frame_validate.h"

namespace adit {

struct FrameLogWriterOptions {
  // Flush each record to the operating system (a crash of the process loses nothing
  // appended). Off only where the log can be made again exactly -- the simulator's runner,
  // whose run is fixed by its scenario and seed -- so records go out in large buffers.
  bool flush_each_record = true;
  bool sync_each_record = false;  // fdatasync after each record: power-cut safe, slower
};

class FrameLogWriter {
 public:
  // Creates (truncates) `path` and writes the header.
  static Outcome<std::unique_ptr<FrameLogWriter>> Create(const std::string& path, const SensorTable& sensors,
                                                        FrameLogWriterOptions options = {});
  ~FrameLogWriter();
  FrameLogWriter(const FrameLogWriter&) = delete;
  FrameLogWriter& operator=(const FrameLogWriter&) = delete;

  // Validates, writes and flushes one record. An error names the frame and why.
  Status Append(const Frame& frame);
  // Flushes and closes; further Appends are errors.
  Status Close();

  std::int64_t records_written() const { return records_written_; }

 private:
  FrameLogWriter(std::FILE* file, std::string path, SensorTable sensors, FrameLogWriterOptions options);
  Status WriteBytes(const std::string& bytes);

  std::FILE* file_;
  std::string path_;
  SensorTable sensors_;
  FrameLogWriterOptions options_;
  TimeOrderCheck time_order_;
  std::int64_t records_written_ = 0;
};

}  // namespace adit
