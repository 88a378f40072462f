// SystemParams: the paper's defaults, the elastic cube, validate()'s errors, each of which
// names the offending key (the name a user would write in a scene file), and the listing of
// its fields (visit_fields) that the checkpoint's fingerprint hashes.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "syncseg/core/constants.hpp"
#include "syncseg/edmd/params.hpp"
#include "syncseg/edmd/simulation.hpp"

using namespace syncseg;
using namespace syncseg::edmd;

namespace {

using core::kNaN;

bool contains(const std::string& haystack, const std::string& needle) {
  return haystack.find(needle) != std::string::npos;
}

// `p` must fail validate() -- and the Simulation constructor -- with a ParameterError
// naming `key` (in name() and in the message).
void require_rejected(const SystemParams& p, const std::string& key) {
  INFO("expecting a ParameterError for " << key);
  bool thrown = false;
  try {
    p.validate();
  } catch (const core::ParameterError& e) {
    thrown = true;
    CHECK(e.name() == key);
    CHECK(contains(e.what(), key));
    CHECK_FALSE(e.allowed().empty());
  }
  CHECK(thrown);
  CHECK_THROWS_AS(Simulation(p), core::ParameterError);
}

SystemParams small_bilayer() {
  SystemParams p = paper_bilayer();
  p.box = 10.0;
  p.counts = {30, 30};
  return p;
}

}  // namespace

TEST_CASE("params: paper_bilayer() is the paper's system and valid", "[params]") {
  const SystemParams p = paper_bilayer();
  REQUIRE_NOTHROW(p.validate());
  CHECK(p.geometry == Geometry::Bilayer);
  CHECK(p.total() == 3136);
  CHECK(p.counts.size() == 2);
  CHECK(p.counts[0] == p.counts[1]);
  CHECK(p.box == 60.0);
  CHECK(p.room == 0.5);  // h = 1.5
  CHECK(p.drive.amplitude == 0.1);
  CHECK(p.drive.frequency == 50.0);
  CHECK(p.period() == 1.0 / 50.0);
  CHECK(p.gravity == 980.0);
  CHECK(p.restitution.plate[0] == 0.5);
  CHECK(p.restitution.plate[1] == 0.8);
  CHECK(p.restitution.pair[0][0] == 0.5);
  CHECK(p.restitution.pair[1][1] == 0.8);
  CHECK(p.restitution.pair[0][1] == 0.7);
  CHECK(p.restitution.pair[1][0] == 0.7);
  CHECK(p.tc > 0.0);
  CHECK(p.tc < 0.01 * p.period());  // far below the flight time between plates
  CHECK(std::string(to_string(Geometry::Bilayer)) == "bilayer");
  CHECK(std::string(to_string(Geometry::PeriodicCube)) == "periodic cube");
}

TEST_CASE("params: elastic_cube has the requested packing fraction, no gravity, ε = 1", "[params]") {
  const double phi = GENERATE(0.01, 0.05, 0.3);
  const std::int64_t n = GENERATE(64, 1000);
  const SystemParams p = elastic_cube(n, phi, 9);
  REQUIRE_NOTHROW(p.validate());
  CHECK(p.geometry == Geometry::PeriodicCube);
  CHECK(p.gravity == 0.0);
  CHECK(p.total() == n);
  CHECK(p.seed == 9);
  CHECK(p.tc == 0.0);
  CHECK(p.restitution.size() == 1);
  CHECK(p.restitution.plate[0] == 1.0);
  CHECK(p.restitution.pair[0][0] == 1.0);
  // n beads of volume π/6 fill a fraction φ of L³ (to the rounding of a cube root).
  const double measured = double(n) * core::kPi / 6.0 / std::pow(p.box, 3);
  CHECK(measured == Approx(phi).epsilon(1e-13));
}

TEST_CASE("params: elastic_cube rejects impossible packing fractions", "[params]") {
  for (const double phi : {0.0, -0.1, 0.5, kNaN}) {
    INFO("phi = " << phi);
    CHECK_THROWS_AS(elastic_cube(100, phi), core::ParameterError);
    try {
      elastic_cube(100, phi);
    } catch (const core::ParameterError& e) {
      CHECK(e.name() == "packing_fraction");
    }
  }
}

TEST_CASE("params: total() sums the species", "[params]") {
  SystemParams p = paper_bilayer();
  p.counts = {3, 0};
  CHECK(p.total() == 3);
  p.restitution.species = {"A", "B", "C"};
  p.restitution.plate = {0.5, 0.6, 0.7};
  p.restitution.pair = {{0.5, 0.5, 0.5}, {0.5, 0.6, 0.6}, {0.5, 0.6, 0.7}};
  p.counts = {1, 2, 4};
  CHECK(p.total() == 7);
  p.box = 10.0;
  CHECK_NOTHROW(p.validate());
}

TEST_CASE("params: restitution above 1 names the species or the pair", "[params]") {
  SystemParams p = small_bilayer();
  p.restitution.plate[1] = 1.2;
  require_rejected(p, "species.B.restitution");
  p = small_bilayer();
  p.restitution.pair[0][1] = p.restitution.pair[1][0] = 1.01;
  require_rejected(p, "restitution.pair.AB");
  p = small_bilayer();
  p.restitution.pair[0][0] = -0.1;
  require_rejected(p, "restitution.pair.AA");
}

TEST_CASE("params: the gap must hold a single layer, 0 < H < 1", "[params]") {
  for (const double h : {1.0, 1.5, 0.0, -0.2, kNaN}) {
    INFO("H = " << h);
    SystemParams p = small_bilayer();
    p.room = h;
    require_rejected(p, "gap.H");
  }
  SystemParams p = small_bilayer();
  p.room = 0.999;
  CHECK_NOTHROW(p.validate());
}

TEST_CASE("params: species counts", "[params]") {
  SystemParams p = small_bilayer();
  p.counts = {10, -1};
  require_rejected(p, "species.B.count");
  p.counts = {10};
  require_rejected(p, "counts.size");
  p.counts = {0, 0};
  require_rejected(p, "beads");
  p.counts = {0, 5};  // an empty species is allowed
  CHECK_NOTHROW(p.validate());
  CHECK_NOTHROW(Simulation(p));
}

TEST_CASE("params: too many beads for the box", "[params]") {
  SystemParams p = small_bilayer();  // L = 10: at most 10² beads in the layer
  p.counts = {50, 50};
  CHECK_NOTHROW(p.validate());
  CHECK_NOTHROW(Simulation(p));
  p.counts = {50, 51};
  require_rejected(p, "beads");

  SystemParams c = elastic_cube(64, 0.1);
  c.box = 5.5;  // at most floor(L)³ = 125 beads
  c.counts = {125};
  CHECK_NOTHROW(c.validate());
  CHECK_NOTHROW(Simulation(c));
  c.counts = {126};
  require_rejected(c, "beads");
}

TEST_CASE("params: gravity is non-negative, and zero in the periodic cube", "[params]") {
  SystemParams c = elastic_cube(100, 0.05);
  c.gravity = 980.0;
  require_rejected(c, "gravity");
  SystemParams p = small_bilayer();
  p.gravity = -1.0;
  require_rejected(p, "gravity");
  p.gravity = 0.0;  // the analytic limit is allowed between plates
  CHECK_NOTHROW(p.validate());
}

TEST_CASE("params: box, drive and model parameters", "[params]") {
  SystemParams p = small_bilayer();
  p.box = 2.5;
  p.counts = {1, 1};
  require_rejected(p, "box");
  p.box = kNaN;
  require_rejected(p, "box");
  p.box = 3.99;  // three cells across: refused (regression_small_box_test)
  require_rejected(p, "box");
  p.box = kMinBox;  // four cells across
  CHECK_NOTHROW(p.validate());

  p = small_bilayer();
  p.drive.frequency = 0.0;
  require_rejected(p, "drive.frequency");
  p = small_bilayer();
  p.drive.amplitude = -0.1;
  require_rejected(p, "drive.amplitude");
  p = small_bilayer();
  p.tc = -1e-6;
  require_rejected(p, "tc");
  p = small_bilayer();
  p.roughness = -1.0;
  require_rejected(p, "roughness");
  p = small_bilayer();
  p.initial_speed = kNaN;
  require_rejected(p, "initial_speed");

  SystemParams c = elastic_cube(27, 0.05);
  c.box = 2.0;
  c.counts = {8};
  require_rejected(c, "box");
}

namespace {

// The number of fields of an aggregate: the most initialisers T{...} accepts, each of a
// type that converts to anything. It sees a field the day it is added, which a hand-kept
// list (or a count written in a test) cannot.
struct AnyField {
  template <class T>
  operator T() const;  // never called: only unevaluated in field_count
};
template <class T, class... Fields>
constexpr std::size_t field_count() {
  if constexpr (requires { T{Fields{}..., AnyField{}}; }) return field_count<T, Fields..., AnyField>();
  else return sizeof...(Fields);
}

// Changes the field visit_fields lists `target`-th (no other); a field of a new type does
// not compile until it has an overload here.
struct Perturb {
  int target;
  int k = 0;
  bool hit() { return k++ == target; }
  void operator()(const char*, Geometry& g) {
    if (hit()) g = g == Geometry::Bilayer ? Geometry::PeriodicCube : Geometry::Bilayer;
  }
  void operator()(const char*, double& v) {
    if (hit()) v = 2.0 * v + 1.0;
  }
  void operator()(const char*, std::uint64_t& v) {
    if (hit()) ++v;
  }
  void operator()(const char*, core::RestitutionTable& t) {
    if (hit()) t.plate[1] += 0.125;
  }
  void operator()(const char*, std::vector<std::int64_t>& counts) {
    if (hit()) ++counts[1];
  }
};

}  // namespace

TEST_CASE("params: visit_fields lists every field of SystemParams once", "[params][fingerprint]") {
  std::vector<std::string> names;
  const SystemParams p;
  visit_fields(p, [&](const char* name, const auto&) { names.emplace_back(name); });
  std::vector<std::string> top;  // "drive.amplitude" and "drive.frequency" are SystemParams::drive
  std::size_t drive = 0;
  for (const std::string& n : names) {
    const std::string head = n.substr(0, n.find('.'));
    if (head == "drive") ++drive;
    if (std::find(top.begin(), top.end(), head) == top.end()) top.push_back(head);
  }
  CHECK(top.size() == field_count<SystemParams>());
  CHECK(drive == field_count<core::Drive>());
  // The fingerprint encodes the table's fields by hand (species, plate, pair): one more
  // must be added to fingerprint() in params.cpp, then counted here.
  CHECK(field_count<core::RestitutionTable>() == 3);
  CHECK(field_names() == "geometry, drive.amplitude, drive.frequency, room, gravity, box, restitution, counts, tc, "
                         "roughness, seed, initial_speed");
}

TEST_CASE("params: the fingerprint changes with every listed field", "[params][fingerprint]") {
  const SystemParams base;
  const std::uint64_t unchanged = fingerprint(base);
  int listed = 0;
  visit_fields(base, [&](const char*, const auto&) { ++listed; });
  for (int target = 0; target < listed; ++target) {
    SystemParams p = base;
    visit_fields(p, Perturb{target});
    INFO("field " << target);
    CHECK(fingerprint(p) != unchanged);
  }
  SystemParams renamed = base;
  renamed.restitution.species[0] += "2";  // "A2"
  CHECK(fingerprint(renamed) != unchanged);
  SystemParams other_pair = base;
  other_pair.restitution.pair[0][1] = other_pair.restitution.pair[1][0] = 0.6;
  CHECK(fingerprint(other_pair) != unchanged);
}

TEST_CASE("params: fingerprints are those of the checkpoints already written", "[params][fingerprint]") {
  // Values of the checkpoints of version 6 (FNV-1a of the fields' bytes): a change here
  // would refuse every checkpoint written so far.
  CHECK(fingerprint(paper_bilayer()) == 0x98ca19e05ec73795ull);
  SystemParams rough = paper_bilayer();
  rough.roughness = 0.3, rough.seed = 7, rough.box = 30, rough.counts = {300, 400};
  CHECK(fingerprint(rough) == 0x6aac4b3d09902033ull);
  CHECK(fingerprint(elastic_cube(2000, 0.3, 3)) == 0x4f880a50876f110cull);
}
