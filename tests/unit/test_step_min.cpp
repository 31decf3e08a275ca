// group_step_min (time/step_min.h), pick_dt's read-only pass, against the general loop it
// replaces: the same smallest step and the same controlling id on random groups with dead
// elements, NaN steps, mass-scaled elements and many equal steps (a regular mesh), at every
// length around the 4-lane blocks.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include "time/step_min.h"

namespace {

// pick_dt's loop (before the read-only pass): running (dmin, who), who from 0.
weft::StepMin reference(const std::vector<double>& sdt, const std::vector<double>& ms,
                        const std::vector<uint8_t>& alive, const std::vector<int64_t>& ids,
                        double scale) {
  double dmin = std::numeric_limits<double>::infinity();
  int64_t who = 0;
  for (size_t e = 0; e < sdt.size(); ++e) {
    if (!alive[e]) continue;
    const double de = sdt[e] * (ms[e] == 1.0 ? 1.0 : std::sqrt(ms[e])) * scale;
    if (de < dmin || (de == dmin && ids[e] < who)) {
      dmin = de;
      who = ids[e];
    }
  }
  return {dmin, who};
}

uint64_t bits(double d) {
  uint64_t u;
  std::memcpy(&u, &d, sizeof u);
  return u;
}

}  // namespace

TEST(StepMin, same_step_and_controlling_element_as_the_general_loop) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  int tried = 0;
  for (int n = 0; n <= 37; ++n) {
    for (int rep = 0; rep < 200; ++rep) {
      std::vector<double> sdt(n), ms(n);
      std::vector<uint8_t> alive(n);
      std::vector<int64_t> ids(n);
      const int kind = rep % 4;  // 0 random, 1 few distinct values (ties), 2 all equal, 3 extremes
      for (int e = 0; e < n; ++e) {
        ids[e] = 1 + static_cast<int64_t>(uni(rng) * 1000);  // unsorted, repeated ids too
        alive[e] = uni(rng) < 0.8;
        ms[e] = uni(rng) < 0.7 ? 1.0 : 1.0 + 3.0 * uni(rng);
        sdt[e] = kind == 0 ? 1e-6 * uni(rng) : kind == 1 ? 1e-6 * (1 + (rng() % 3)) : 2e-7;
        if (kind == 3) {
          const double r = uni(rng);
          sdt[e] = r < 0.2 ? std::nan("") : r < 0.4 ? std::numeric_limits<double>::infinity()
                   : r < 0.5 ? 0.0 : 1e-7 * r;
        }
      }
      const double scale = rep % 3 == 0 ? 1.0 : 0.97;
      const weft::StepMin ref = reference(sdt, ms, alive, ids, scale);
      const weft::StepMin got = weft::group_step_min(sdt.data(), ms.data(), alive.data(), ids.data(), scale, n);
      // pick_dt merges a group's pair into its running (dmin, who = 0) as below.
      double dmin = std::numeric_limits<double>::infinity();
      int64_t who = 0;
      if (got.dt < dmin) {
        dmin = got.dt;
        who = got.id;
      } else if (got.dt == dmin && got.id < who) {
        who = got.id;
      }
      ASSERT_EQ(bits(dmin), bits(ref.dt)) << "n " << n << " rep " << rep;
      ASSERT_EQ(who, ref.id) << "n " << n << " rep " << rep;
      ++tried;
    }
  }
  EXPECT_EQ(tried, 38 * 200);
}
