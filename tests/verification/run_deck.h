#pragma once
// A deck run into an output folder of its own, for the tests that read weft's files afterwards
// (glstat.csv, matsum.csv, rwforc.csv, nodout.csv, erosion.csv, d3plot): the read, the options,
// the solver and the "did it complete" check that every such test needs, in one place. Each
// test keeps its own deck, options and checks.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <memory>
#include <string>

#include "deck_builder.h"
#include "io/keyword_reader.h"
#include "time/solver.h"

namespace weft::testing {

// A fresh, empty folder weft_test_<name>_<pid> under the system temp folder: the process id keeps
// parallel ctest runs of one program apart, and emptying it first means a rerun never reads an
// older run's files as its own.
inline std::filesystem::path test_dir(const std::string& name) {
  const auto d = std::filesystem::temp_directory_path() /
                 ("weft_test_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

struct DeckRun {
  std::filesystem::path dir;
  std::unique_ptr<weft::Model> model;    // the solver refers to it: kept alive beside it
  std::unique_ptr<weft::Solver> solver;  // for the state after the run (x, v, erosion causes)
  weft::RunResult result;
};

// What the run is expected to end as; anything else is a test failure carrying the solver's
// message (a run that fails where it should complete must not be read as a result).
enum class Expect { completed, failed };

// Runs `model` with options `o` (the progress line always off) into test_dir(name), or into
// o.out_dir where the test set one.
inline DeckRun run_model(weft::Model model, const std::string& name, weft::RunOptions o = {},
                         Expect expect = Expect::completed) {
  DeckRun run;
  run.dir = o.out_dir != weft::RunOptions{}.out_dir ? std::filesystem::path(o.out_dir) : test_dir(name);
  o.out_dir = run.dir.string();
  o.progress = 0;
  run.model = std::make_unique<weft::Model>(std::move(model));
  run.solver = std::make_unique<weft::Solver>(*run.model, plugins(), o);
  run.result = run.solver->run();
  if (expect == Expect::completed) {
    EXPECT_EQ(run.result.status, weft::RunResult::Status::completed) << name << ": " << run.result.message;
  } else if (expect == Expect::failed) {
    EXPECT_EQ(run.result.status, weft::RunResult::Status::failed) << name << ": " << run.result.message;
  }
  return run;
}

// The same for a deck held as text (named <name>.k in the reader's messages).
inline DeckRun run_deck(const std::string& deck, const std::string& name, weft::RunOptions o = {},
                        Expect expect = Expect::completed) {
  return run_model(weft::read_deck_text(deck, name + ".k", *plugins()), name, std::move(o), expect);
}

}  // namespace weft::testing
