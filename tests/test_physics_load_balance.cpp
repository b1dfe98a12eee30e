// The load balance of the step passes (solver/load_balance.h): boundaries cover all particles,
// stay ordered, and move to where measured times are equal.
#include <catch2/catch.hpp>

#include <numeric>
#include <vector>

#include "solver/load_balance.h"

namespace {

using demcal::PassBalancer;

std::vector<int64_t> unit_costs(int n) {
  std::vector<int64_t> p(n + 1);
  std::iota(p.begin(), p.end(), 0);
  return p;
}

// Feeds the balancer the times of a pass whose particle i costs cost(i) seconds.
template <class Cost>
void simulate(PassBalancer& b, Cost cost, int updates) {
  for (int u = 0; u < updates * PassBalancer::kStepsPerUpdate; ++u) {
    for (int t = 0; t < b.parts(); ++t) {
      double s = 0.0;
      for (int i = b.bounds()[t]; i < b.bounds()[t + 1]; ++i) s += cost(i);
      b.record(t, s);
    }
    b.end_step();
  }
}

}  // namespace

TEST_CASE("PassBalancer starts from equal model cost and covers every particle", "[balance]") {
  PassBalancer b;
  b.set_threads(3);
  b.set_costs(unit_costs(300));
  REQUIRE(b.covers(300));
  REQUIRE_FALSE(b.covers(301));
  CHECK(b.bounds()[0] == 0);
  CHECK(b.bounds()[1] == 100);
  CHECK(b.bounds()[2] == 200);
  CHECK(b.bounds()[3] == 300);
}

TEST_CASE("PassBalancer moves the boundary to equal measured time", "[balance]") {
  // The first 200 of 1000 particles cost 5x the others (a dense pile beside free fall): the
  // total is 200 * 5 + 800 = 1800 s, and half of it, 900 s, is reached at particle 180.
  PassBalancer b;
  b.set_threads(2);
  b.set_costs(unit_costs(1000));
  CHECK(b.bounds()[1] == 500);
  simulate(b, [](int i) { return i < 200 ? 5.0 : 1.0; }, 30);
  CHECK(b.bounds()[1] >= 178);
  CHECK(b.bounds()[1] <= 182);
  // The learned split survives a rebuild with the same costs.
  b.set_costs(unit_costs(1000));
  CHECK(b.bounds()[1] >= 178);
  CHECK(b.bounds()[1] <= 182);
}

TEST_CASE("PassBalancer keeps boundaries ordered with many threads and idle ranges",
          "[balance]") {
  PassBalancer b;
  b.set_threads(4);
  b.set_costs(unit_costs(10));
  simulate(b, [](int i) { return i == 0 ? 100.0 : 0.0; }, 20);
  REQUIRE(b.covers(10));
  for (int t = 0; t < 4; ++t) CHECK(b.bounds()[t] <= b.bounds()[t + 1]);
  b.set_costs(unit_costs(0));
  REQUIRE(b.covers(0));
  simulate(b, [](int) { return 1.0; }, 2);
  CHECK(b.bounds()[4] == 0);
}
