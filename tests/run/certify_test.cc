// The certification report on hand-made runs: requirements parse from markdown lines;
// every expectation of every run appears under its requirement with its verdict and
// figures; a requirement no scenario shows is "not shown"; every failure carries the line
// that reproduces it; the JSON counts what the markdown shows.
#include <catch2/catch.hpp>

#include "run/certify.h"

namespace adit::run {
namespace {

TEST_CASE("requirements are the REQ-n lines of a markdown file") {
  Outcome<std::vector<Requirement>> reqs =
      ParseRequirements("# R\n\n- REQ-1: never collide\n- **REQ-7**: methane >= 1.5 % => retract\ntext\n", "r.md");
  REQUIRE(reqs.ok());
  REQUIRE(reqs.value().size() == 2);
  CHECK(reqs.value()[1].id == "REQ-7");
  CHECK(reqs.value()[1].statement == "methane >= 1.5 % => retract");
  CHECK(ParseRequirements("REQ-1: a\nREQ-1: b\n", "r.md").error().message == "r.md:2: duplicate REQ-1");
  CHECK(ParseRequirements("nothing\n", "r.md").error().message == "r.md: no requirements (lines 'REQ-n: statement')");
}

TEST_CASE("the report lists every expectation under its requirement, with reproduction lines") {
  CertifyInput in;
  in.catalogue = "cat";
  in.commit = "abc";
  in.seeds = 2;
  in.requirements = {{"REQ-1", "never collide"}, {"REQ-2", "exit"}, {"REQ-3", "unshown"}};
  for (std::uint64_t seed = 1; seed <= 2; ++seed) {
    CertifiedRun run;
    run.scenario = "s";
    run.reproduce = "adit run s.yaml --seed " + std::to_string(seed);
    run.result.seed = seed;
    run.result.facts.outcome = "exited";
    ExpectationResult a{"no_hit", "REQ-1", "never_collided", true, "never collide", "no collision", std::nullopt};
    ExpectationResult b{"out", "REQ-2", "exited_near_start", seed == 1, "within 5 m", "7.00 m", 7.0};
    ExpectationResult c{"extra", "", "driven_min", true, "drive", "drove", 3.0};
    run.result.expectations = {a, b, c};
    in.runs.push_back(run);
  }
  const CertifyReport report = BuildCertifyReport(in);
  CHECK(report.checks_failed == 1);
  const std::string& md = report.markdown;
  CHECK(md.find("| REQ-1 | pass | 2 / 2 |") != std::string::npos);
  CHECK(md.find("| REQ-2 | fail | 1 / 2 |") != std::string::npos);
  CHECK(md.find("| REQ-3 | not shown | 0 / 0 |") != std::string::npos);
  CHECK(md.find("| s | out | 2 | **FAIL** | within 5 m | 7.00 m |") != std::string::npos);
  CHECK(md.find("| s | extra | 1 | pass |") != std::string::npos);  // under "(none)"
  CHECK(md.find("- s seed 2, out (REQ-2): 7.00 m\n  `adit run s.yaml --seed 2`") != std::string::npos);
  CHECK(md.find("seed 1, out") == std::string::npos);  // seed 1 passed
  CHECK(report.json.find("\"checks\":6,\"checks_failed\":1") != std::string::npos);
  CHECK(report.json.find("{\"id\":\"REQ-3\",\"statement\":\"unshown\",\"verdict\":\"not shown\",\"checks\":[]}") !=
        std::string::npos);
}

}  // namespace
}  // namespace adit::run
