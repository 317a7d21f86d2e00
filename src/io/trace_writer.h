// The output trace: one JSON object per line for what each Core::Step produced, the text
// that golden files hold (docs/formats.md, "Output trace"). Per step, in this order: state
// changes, events, the command (only when it differs from the last one written, so a
// trace records every change of command without repeating 75 Hz of identical ones), the
// heartbeat, and the pose estimate when one exists.
#pragma once

#include <optional>
#include <string>

#include "base/frame.h"
#include "base/step_output.h"
#include "io/json_writer.h"

namespace adit {

class TraceWriter {
 public:
  // Appends the lines for one step to *out.
  void Append(const StepOutput& output, std::string* out);

 private:
  std::optional<Command> last_command_;
};

// A frame as one JSON line, for `adit log cat` (docs/formats.md, "Frames as JSON").
std::string FrameToJson(const Frame& frame, std::int64_t index);

}  // namespace adit
