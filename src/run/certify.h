// Certification: every scenario of a catalogue over seeds 1..N, and a report (markdown and
// JSON) that goes requirement by requirement (docs/requirements.md): the scenarios that show
// it, each expectation's verdict per seed with the measured figures, and the line that
// reproduces every failure. Nothing is relaxed: a failing expectation is a failing verdict.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "base/error.h"
#include "run/runner.h"
#include "run/scenario.h"

namespace adit::run {

struct Requirement {
  std::string id;         // "REQ-7"
  std::string statement;  // "methane >= 1.5 % => retract within 1 s"
};

// Requirements are the lines "REQ-<n>: <statement>" of a markdown file (after any list
// marker or bold marks). Ids must be unique; errors name the file and line.
Outcome<std::vector<Requirement>> ParseRequirements(const std::string& text, const std::string& file_name);

struct CertifiedRun {
  std::string scenario;     // name
  std::string description;
  std::string reproduce;    // the command line that reproduces this run
  RunResult result;
};

struct CertifyInput {
  std::string catalogue;                 // for the report's header
  std::string commit;                    // for the report's header
  std::int64_t seeds = 1;
  std::vector<Requirement> requirements;
  std::vector<CertifiedRun> runs;        // scenario order, then seed order
};

struct CertifyReport {
  std::string markdown;
  std::string json;
  std::int64_t checks_failed = 0;  // expectation x seed verdicts that failed
};

CertifyReport BuildCertifyReport(const CertifyInput& input);

}  // namespace adit::run
