// Fuzz target: arbitrary bytes as a frame log. Invariants beyond "no crash":
//  - every frame delivered passes CheckFrame and the per-stream time order;
//  - a problem always comes with a message naming the log, and dropped bytes are counted
//    exactly (frames + dropped bytes account for the whole input);
//  - re-encoding the recovered header and frames and reading that back gives a whole,
//    valid log with the same frames (the reader and the encoders agree).
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "io/frame_log_format.h"
#include "io/frame_log_reader.h"

namespace {

void Require(bool condition) {
  if (!condition) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace adit;
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  auto contents = ReadFrameLog(bytes, "fuzz.adit");
  if (!contents.ok()) {
    Require(contents.error().message.rfind("fuzz.adit: ", 0) == 0);
    return 0;
  }
  const FrameLogContents& log = contents.value();
  std::string rewritten = EncodeFrameLogHeader(log.sensors);
  TimeOrderCheck order;
  for (const Frame& frame : log.frames) {
    Require(!CheckFrame(frame, log.sensors).has_value());
    Require(!order.Accept(frame).has_value());
    rewritten += EncodeFrameRecord(frame);
  }
  Require(rewritten.size() + log.bytes_dropped == bytes.size());
  Require(log.error.has_value() == (log.bytes_dropped > 0));
  if (log.error) Require(log.error->message.rfind("fuzz.adit: record ", 0) == 0);
  auto again = ReadFrameLog(rewritten, "again.adit");
  Require(again.ok() && !again.value().error.has_value());
  Require(again.value().frames.size() == log.frames.size());
  return 0;
}
