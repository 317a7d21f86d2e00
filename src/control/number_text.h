// Figures in control's reason sentences: two decimals via std::to_chars (locale-free and
// the same on every compiler), -0.00 folded into 0.00. Same rules as mission/reason_text.h;
// both should move to one base/ helper when base grows one.
#pragma once

#include <string>

namespace adit {

std::string FormatFixed2(double value);

}  // namespace adit
