// The core's parameter tree: defaults valid, every group reachable from YAML, invalid
// values refused with the group named, print -> parse gives the same tree.
#include <catch2/catch.hpp>

#include "core/core_params.h"
#include "io/params_yaml.h"

namespace adit {

TEST_CASE("the default parameters are valid") {
  std::string why;
  CHECK(CoreParams{}.IsValid(&why));
}

TEST_CASE("a YAML file overrides any group; invalid values are refused naming the group") {
  auto params = ParseCoreParams("vehicle:\n  width_m: 1.5\nsupervisor:\n  ch4_retract_pct: 1.2\n", "p.yaml");
  REQUIRE(params.ok());
  CHECK(params.value().vehicle.width_m == 1.5);
  CHECK(params.value().supervisor.ch4_retract_pct == 1.2);
  CHECK(params.value().route.lookahead_m == RouteParams{}.lookahead_m);
  auto bad = ParseCoreParams("vehicle:\n  width_m: -1\n", "p.yaml");
  REQUIRE_FALSE(bad.ok());
  CHECK(bad.error().message.rfind("p.yaml: invalid: vehicle: ", 0) == 0);
  auto unknown = ParseCoreParams("reflex:\n  margin: 1\n", "p.yaml");
  REQUIRE_FALSE(unknown.ok());
  CHECK(unknown.error().message.rfind("p.yaml:2: unknown key 'reflex.margin'", 0) == 0);
}

TEST_CASE("printing the core's tree and parsing it back gives the same tree") {
  CoreParams params;
  params.gap_follower.cruise_speed_mps = 0.2;
  params.supervisor.gas_watchdog_enabled = false;
  const std::string printed = PrintParamsYaml(DescribeParams(params, "core"));
  auto parsed = ParseCoreParams(printed, "printed.yaml");
  REQUIRE(parsed.ok());
  CHECK(PrintParamsYaml(DescribeParams(parsed.value(), "core")) == printed);
}

}  // namespace adit
