// The strict parameter reader: defaults kept, unknown/duplicate keys and bad values named
// with file and line, and print -> read giving the same tree.
#include <catch2/catch.hpp>

#include <string>

#include "base/params.h"
#include "base/vehicle.h"
#include "io/params_yaml.h"

namespace adit {
namespace {

struct Inner {
  std::int64_t count = 3;
  bool enabled = true;
  template <class V>
  void VisitFields(V& v) {
    v.Field("count", count, "", "a count");
    v.Field("enabled", enabled, "", "a flag");
  }
};

struct Outer {
  double gain = 0.5;
  Inner inner;
  VehicleParams vehicle;
  template <class V>
  void VisitFields(V& v) {
    v.Field("gain", gain, "1/s", "a gain");
    v.Group("inner", inner, "an inner group");
    v.Group("vehicle", vehicle, "the vehicle");
  }
};

Status Read(const std::string& text, Outer* params) {
  return ReadParamsYaml(text, "p.yaml", DescribeParams(*params, "root"));
}

}  // namespace

TEST_CASE("keys given are set, keys left out keep their defaults") {
  Outer p;
  REQUIRE_FALSE(Read("gain: 2.5\ninner:\n  count: 7\n", &p).has_value());
  CHECK(p.gain == 2.5);
  CHECK(p.inner.count == 7);
  CHECK(p.inner.enabled);
  CHECK(p.vehicle.width_m == 1.2);
}

TEST_CASE("errors name the file, the line and the key") {
  Outer p;
  auto unknown = Read("gain: 1\ninner:\n  cuont: 7\n", &p);
  REQUIRE(unknown.has_value());
  CHECK(unknown->message == "p.yaml:3: unknown key 'inner.cuont' in 'inner' (known: count, enabled)");
  auto type = Read("gain: fast\n", &p);
  REQUIRE(type.has_value());
  CHECK(type->message == "p.yaml:1: gain: expected a finite number, got 'fast'");
  auto dup = Read("gain: 1\ngain: 2\n", &p);
  REQUIRE(dup.has_value());
  CHECK(dup->message == "p.yaml:2: duplicate key 'gain'");
  auto flag = Read("inner:\n  enabled: yes\n", &p);
  REQUIRE(flag.has_value());
  CHECK(flag->message == "p.yaml:2: inner.enabled: expected true or false, got 'yes'");
  CHECK(Read("inner: [1, 2]\n", &p).has_value());
  CHECK(Read("gain: .nan\n", &p).has_value());
  CHECK(Read("inner:\n  count: 1.5\n", &p).has_value());
  auto syntax = Read("gain: [1,\n", &p);
  REQUIRE(syntax.has_value());
  CHECK(syntax->message.rfind("p.yaml:", 0) == 0);
}

TEST_CASE("printing the tree and reading it back gives the same tree") {
  Outer p;
  p.gain = 0.1 + 0.2;  // not a short decimal: the printer must round-trip it exactly
  p.inner.count = -4;
  p.inner.enabled = false;
  p.vehicle.width_m = 1.0 / 3.0;
  const std::string printed = PrintParamsYaml(DescribeParams(p, "root"));
  Outer q;
  REQUIRE_FALSE(Read(printed, &q).has_value());
  CHECK(q.gain == p.gain);
  CHECK(q.inner.count == -4);
  CHECK_FALSE(q.inner.enabled);
  CHECK(q.vehicle.width_m == p.vehicle.width_m);
  CHECK(PrintParamsYaml(DescribeParams(q, "root")) == printed);
}

}  // namespace adit
