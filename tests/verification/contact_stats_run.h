#pragma once
// A run with WEFT_CONTACT_STATS set: the end state and the statistics the contact plugins print
// to stderr when the solver is destroyed (searches, remakes, projections), for the tests that
// compare a contact setting's results bit for bit and count what it saved.
#include <gtest/gtest.h>

#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include "plugin/loader.h"
#include "time/solver.h"

namespace weft::testing {

struct StatsRun {
  std::vector<double> x, v;
  weft::Energies energies;
  std::string stats;  // the captured stderr of the run, statistics lines included
};

inline StatsRun run_with_contact_stats(const weft::Model& model, std::shared_ptr<const weft::Registry> reg,
                                       int threads) {
  StatsRun out;
  setenv("WEFT_CONTACT_STATS", "1", 1);
  ::testing::internal::CaptureStderr();
  {
    weft::RunOptions o;
    o.write_files = false;
    o.progress = 0;
    o.threads = threads;
    weft::Solver s(model, reg, o);
    const auto r = s.run();
    EXPECT_EQ(r.status, weft::RunResult::Status::completed) << r.message;
    out.x = s.x();
    out.v = s.v();
    out.energies = r.energies;
  }  // the plugins print their statistics here, as the solver goes
  out.stats = ::testing::internal::GetCapturedStderr();
  unsetenv("WEFT_CONTACT_STATS");
  return out;
}

// Two ends of the same deck under two contact settings (or thread counts) bit for bit: the
// sliding energy, every position and every velocity. End: any struct with sliding, x and v.
template <class End>
void expect_same_end(const End& a, const End& b, const char* what) {
  EXPECT_EQ(a.sliding, b.sliding) << what;
  ASSERT_EQ(a.x.size(), b.x.size()) << what;
  for (size_t i = 0; i < a.x.size(); ++i) {
    ASSERT_EQ(a.x[i], b.x[i]) << what << ", dof " << i;
    ASSERT_EQ(a.v[i], b.v[i]) << what << ", dof " << i;
  }
}

}  // namespace weft::testing
