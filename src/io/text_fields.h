// Splitting and number parsing for the whitespace-separated text files adit reads
// (TUM trajectories, relations files): one definition for every reader of such files.
#pragma once

#include <string_view>
#include <vector>

namespace adit {

// The words of `line`, split on spaces, tabs and carriage returns.
std::vector<std::string_view> SplitWords(std::string_view line);

// Parses the whole of `word` as a finite double (strtod syntax: "1e-05", "-2.5").
bool ParseFiniteDouble(std::string_view word, double* value);

}  // namespace adit
