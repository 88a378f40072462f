// The binary serializer: round trips through bytes and streams, the refusal of short or
// corrupt input, and FNV-1a's published test vectors.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "syncseg/edmd/serialize.hpp"

using namespace syncseg::edmd;

namespace {

struct Pod {  // no padding: its bytes are all its values'
  double x;
  std::int32_t k, m;
};

void write_sample(BinaryWriter& w) {
  w.put(std::uint32_t{0x53594e43});
  w.put(Pod{2.5, -3, 4});
  w.put_string("species A");
  w.put_vector(std::vector<double>{1.0, -0.0, 1e300});
  w.put_vector(std::vector<std::uint8_t>{});
}

// What write_sample wrote, read and thrown away: throws on a short input.
void read_sample(BinaryReader& r) {
  r.get<std::uint32_t>();
  r.get<Pod>();
  r.get_string();
  std::vector<double> v;
  r.get_vector(v);
  std::vector<std::uint8_t> empty;
  r.get_vector(empty);
}

void check_sample(BinaryReader& r) {
  CHECK(r.get<std::uint32_t>() == 0x53594e43);
  const Pod pod = r.get<Pod>();
  CHECK(pod.x == 2.5);
  CHECK(pod.k == -3);
  CHECK(pod.m == 4);
  CHECK(r.get_string() == "species A");
  std::vector<double> v;
  r.get_vector(v);
  REQUIRE(v.size() == 3);
  CHECK(std::signbit(v[1]));
  CHECK(v[2] == 1e300);
  std::vector<std::uint8_t> empty{1, 2};
  r.get_vector(empty);
  CHECK(empty.empty());
}

}  // namespace

TEST_CASE("serialize: bytes round-trip, little-endian, sizes as uint64", "[serialize]") {
  BinaryWriter w;
  write_sample(w);
  const std::string bytes = w.bytes();
  CHECK(bytes.size() == 4 + sizeof(Pod) + (8 + 9) + (8 + 24) + 8);
  CHECK(bytes.substr(0, 4) == "CNYS");  // 0x53594e43, least significant byte first
  BinaryReader r(bytes);
  check_sample(r);
  CHECK(r.done());
}

TEST_CASE("serialize: a stream round-trips the same bytes, and reads no further", "[serialize]") {
  std::stringstream stream;
  BinaryWriter to_stream(stream);
  write_sample(to_stream);
  BinaryWriter to_bytes;
  write_sample(to_bytes);
  CHECK(stream.str() == to_bytes.bytes());
  stream << "after";
  BinaryReader r(stream);
  check_sample(r);
  std::string rest;
  stream >> rest;
  CHECK(rest == "after");
}

TEST_CASE("serialize: short or corrupt input throws", "[serialize]") {
  BinaryWriter w;
  write_sample(w);
  const std::string bytes = w.bytes();
  for (std::size_t cut = 0; cut < bytes.size(); ++cut) {
    INFO("cut to " << cut << " of " << bytes.size() << " bytes");
    BinaryReader from_bytes(std::string_view(bytes).substr(0, cut));
    CHECK_THROWS_AS(read_sample(from_bytes), std::runtime_error);
    std::istringstream stream(bytes.substr(0, cut));
    BinaryReader from_stream(stream);
    CHECK_THROWS_AS(read_sample(from_stream), std::runtime_error);
  }
  BinaryWriter huge;
  huge.put(std::uint64_t{1} << 62);  // a vector size no checkpoint holds
  std::istringstream stream(huge.bytes());
  BinaryReader r(stream);
  std::vector<double> v;
  CHECK_THROWS_WITH(r.get_vector(v), "checkpoint: corrupt size");
  BinaryReader over_bytes(huge.bytes());
  CHECK_THROWS_WITH(over_bytes.get_string(), "checkpoint: truncated");  // refused before allocating
}

TEST_CASE("serialize: a sized vector of another size is refused by name", "[serialize]") {
  BinaryWriter w;
  w.put_vector(std::vector<std::int64_t>(5, 1));
  BinaryReader ok(w.bytes());
  std::vector<std::int64_t> v;
  CHECK_NOTHROW(ok.get_vector_sized(v, {5, 0}, "histogram"));
  BinaryReader wrong(w.bytes());
  CHECK_THROWS_WITH(wrong.get_vector_sized(v, {6}, "histogram"),
                    "checkpoint: histogram has 5 entries, the scene's observer expects 6 (written with other "
                    "observer options)");
}

TEST_CASE("serialize: FNV-1a gives the published 64-bit values", "[serialize]") {
  CHECK(fnv1a("") == 0xcbf29ce484222325ull);
  CHECK(fnv1a("a") == 0xaf63dc4c8601ec8cull);
  CHECK(fnv1a("foobar") == 0x85944171f73967e8ull);
  Fnv1a pieces;
  pieces.add_bytes("foo", 3);
  pieces.add_bytes("bar", 3);
  CHECK(pieces.value() == fnv1a("foobar"));
}
