#include "io/frame_log_writer.h"

#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "io/frame_log_format.h"

namespace adit {

Outcome<std::unique_ptr<FrameLogWriter>> FrameLogWriter::Create(const std::string& path, const SensorTable& sensors,
                                                               FrameLogWriterOptions options) {
  if (auto why = CheckSensorTable(sensors)) return Error{path + ": bad sensor table: " + *why};
  std::FILE* file = std::fopen(path.c_str(), "wb");
  if (file == nullptr) return Error{path + ": cannot create: " + std::strerror(errno)};
  // Without a flush per record the bytes go out in 1 MiB writes instead of stdio's default
  // (the file system's block, 4 KiB): a simulated run writes ~300 MB, 70 000 write calls.
  if (!options.flush_each_record && !options.sync_each_record) std::setvbuf(file, nullptr, _IOFBF, 1 << 20);
  std::unique_ptr<FrameLogWriter> writer(new FrameLogWriter(file, path, sensors, options));
  if (Status status = writer->WriteBytes(EncodeFrameLogHeader(sensors))) return *status;
  return writer;
}

FrameLogWriter::FrameLogWriter(std::FILE* file, std::string path, SensorTable sensors, FrameLogWriterOptions options)
    : file_(file), path_(std::move(path)), sensors_(std::move(sensors)), options_(options) {}

FrameLogWriter::~FrameLogWriter() {
  if (file_ != nullptr) std::fclose(file_);
}

Status FrameLogWriter::Append(const Frame& frame) {
  // The message prefix is built only on the error path: Append runs once per frame.
  auto fail = [this](const std::string& why) {
    return Error{path_ + ": frame " + std::to_string(records_written_) + ": " + why};
  };
  if (file_ == nullptr) return fail("the writer is closed");
  if (auto why = CheckFrame(frame, sensors_)) return fail(*why);
  if (auto why = time_order_.Accept(frame)) return fail(*why);
  if (Status status = WriteBytes(EncodeFrameRecord(frame))) return status;
  ++records_written_;
  return std::nullopt;
}

Status FrameLogWriter::WriteBytes(const std::string& bytes) {
  const bool flush = options_.flush_each_record || options_.sync_each_record;
  if (std::fwrite(bytes.data(), 1, bytes.size(), file_) != bytes.size() || (flush && std::fflush(file_) != 0)) {
    return Error{path_ + ": write failed: " + std::strerror(errno)};
  }
  if (options_.sync_each_record && ::fdatasync(fileno(file_)) != 0) {
    return Error{path_ + ": fdatasync failed: " + std::strerror(errno)};
  }
  return std::nullopt;
}

Status FrameLogWriter::Close() {
  if (file_ == nullptr) return std::nullopt;
  const int rc = std::fclose(file_);
  file_ = nullptr;
  if (rc != 0) return Error{path_ + ": close failed: " + std::strerror(errno)};
  return std::nullopt;
}

}  // namespace adit
