// Regression: RestitutionTable::validate() checked row i's length only when it reached
// row i, but its symmetry check read pair[j][i] for j > i first: a short later row was
// read out of bounds. Depending on the row's storage that read stale data (and reported a
// bogus asymmetry instead of the short row) or dereferenced a null pointer.
// Fix: every row's length is checked before any element.
#include <catch2/catch.hpp>

#include <vector>

#include "syncseg/core/params.hpp"

using namespace syncseg::core;

namespace {

void require_short_row_reported(RestitutionTable& t) {
  try {
    t.validate();
    FAIL("validate() accepted a ragged pair table");
  } catch (const ParameterError& e) {
    CHECK(e.name() == "restitution.pair.B.count");
    CHECK(e.value() == 0.0);
  }
}

}  // namespace

TEST_CASE("regression: a short later row of the pair table is reported as such") {
  // Row B emptied in place keeps its old buffer (0.7, 0.8): the old code compared AB =
  // 0.6 with the stale 0.7 and reported an asymmetry.
  RestitutionTable stale;
  stale.pair = {{0.5, 0.6}, {}};
  require_short_row_reported(stale);
  // A freshly built empty row has no buffer at all: the old code read through null.
  RestitutionTable fresh;
  std::vector<std::vector<double>> rows(2);
  rows[0] = {0.5, 0.7};
  fresh.pair = std::move(rows);
  REQUIRE(fresh.pair[1].capacity() == 0);
  require_short_row_reported(fresh);
}
