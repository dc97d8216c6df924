#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <cmath>
#include <sstream>

#include "acausim/models/BuiltinModels.h"
#include "acausim/engine/io/MatWriter.h"
#include "acausim/apps/cli/CommandLine.h"
#include "tests/apps/cli/InProcessCommand.h"
#include "tests/TestFiles.h"

using acausim::test_support::readWholeFile;


using acausim::test_cli::Output;
using acausim::test_cli::run;

namespace {
std::string temporary(const std::string& name) {
  return ::testing::TempDir() + "acausim_cli_" + std::to_string(::getpid()) + "_" + name;  // one set per test process
}
}  // namespace

TEST(CommandLine, ListsOneModelPerLine) {
  const Output o = run({"list"});
  EXPECT_EQ(o.status, 0);
  EXPECT_NE(o.out.find("pendulum_cartesian"), std::string::npos);
  EXPECT_NE(o.out.find("\nresistor_current"), std::string::npos);
}

TEST(CommandLine, DescribeShowsTheCompiledStructure) {
  const Output o = run({"describe", "pendulum_cartesian"});
  EXPECT_EQ(o.status, 0) << o.err;
  EXPECT_NE(o.out.find("differential index:      3"), std::string::npos) << o.out;
  EXPECT_NE(o.out.find("d/dt of (rod constraint"), std::string::npos) << o.out;
  EXPECT_NE(o.out.find("states at t = 0 (2): y vy"), std::string::npos) << o.out;
  EXPECT_NE(o.out.find("Jacobian nonzeros"), std::string::npos) << o.out;
}

TEST(CommandLine, RunWritesCsvAndSummary) {
  const std::string csv = temporary("p.csv"), json = temporary("p.json");
  const Output o = run({"run", "pendulum_cartesian", "--param", "L=1.5", "--t-end", "1", "--dt", "0.5", "--out", csv, "--summary", json});
  ASSERT_EQ(o.status, 0) << o.err;
  const std::string text = readWholeFile(csv);
  EXPECT_EQ(text.substr(0, text.find('\n')), "time,x,y,vx,vy,lambda");
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 4);  // header + t = 0, 0.5, 1
  const std::string summary = readWholeFile(json);
  EXPECT_NE(summary.find("\"period_theory\""), std::string::npos);
  EXPECT_NE(summary.find("\"L\": 1.5"), std::string::npos) << summary;
  EXPECT_NE(summary.find("\"steps\""), std::string::npos);
}

TEST(CommandLine, UnknownParameterFailsLoudly) {
  const Output o = run({"run", "pendulum_cartesian", "--param", "Length=2"});
  EXPECT_EQ(o.status, 2);
  EXPECT_NE(o.err.find("unknown parameter 'Length'"), std::string::npos) << o.err;
}

TEST(CommandLine, UnknownModelAndBadNumbersAreUsageErrors) {
  EXPECT_EQ(run({"run", "pendulum_cartesain"}).status, 2);
  EXPECT_NE(run({"run", "pendulum_cartesain"}).err.find("did you mean 'pendulum_cartesian'"), std::string::npos);
  EXPECT_EQ(run({"run", "pendulum_cartesian", "--t-end", "ten"}).status, 2);
  EXPECT_EQ(run({"run", "pendulum_cartesian", "--bogus"}).status, 2);
  EXPECT_EQ(run({"frobnicate"}).status, 2);
  EXPECT_EQ(run({"--help"}).status, 0);
}

TEST(CommandLine, FailedRunKeepsResultsAndExitsNonZero) {
  // A step budget the run cannot meet: it fails part-way, deterministically.
  const std::string csv = temporary("fail.csv"), json = temporary("fail.json");
  const Output o = run({"run", "pendulum_cartesian", "--max-steps", "300", "--t-end", "2", "--out", csv, "--summary", json});
  EXPECT_EQ(o.status, 1) << o.out;
  EXPECT_NE(o.err.find("exceeded 300 integrator steps at t = "), std::string::npos) << o.err;
  const std::string text = readWholeFile(csv);
  EXPECT_GT(std::count(text.begin(), text.end(), '\n'), 20);
  EXPECT_NE(readWholeFile(json).find("\"status\": \"failed\""), std::string::npos);
}

TEST(CommandLine, StructuralParametersRecompile) {
  const Output o = run({"describe", "mass_chain", "--param", "n=3"});
  EXPECT_EQ(o.status, 0) << o.err;
  EXPECT_NE(o.out.find("structural parameter n = 3"), std::string::npos);
  EXPECT_NE(o.out.find("states at t = 0 (6)"), std::string::npos) << o.out;
  EXPECT_EQ(run({"describe", "mass_chain", "--param", "n=2.5"}).status, 2);
}

// run --out FILE.mat writes the OpenModelica/Dymola layout; read back, its series equal the
// CSV written by the same run to the CSV's 15 significant digits.
TEST(CommandLine, MatOutputHoldsTheSameSeriesAsCsv) {
  const std::string mat = temporary("p.mat"), csv = temporary("p2.csv");
  ASSERT_EQ(run({"run", "pendulum_cartesian", "--t-end", "1", "--dt", "0.1", "--out", mat, "--quiet"}).status, 0);
  ASSERT_EQ(run({"run", "pendulum_cartesian", "--t-end", "1", "--dt", "0.1", "--out", csv, "--quiet"}).status, 0);
  const acausim::MatResult m = acausim::readMatFile(mat);
  std::istringstream lines(readWholeFile(csv));
  std::string line;
  std::getline(lines, line);  // header
  const auto x = m.values("x"), time = m.values("time");
  ASSERT_EQ(x.size(), 11u);
  for (std::size_t i = 0; std::getline(lines, line); ++i) {
    std::istringstream fields(line);
    double t, xv;
    char comma;
    fields >> t >> comma >> xv;
    EXPECT_NEAR(time[i], t, 1e-14 * (1 + std::fabs(t)));
    EXPECT_NEAR(x[i], xv, 1e-13);
  }
  EXPECT_DOUBLE_EQ(m.values("L")[0], 1.0);  // parameters in data_1
}

// `acausim --help` points at `acausim sweep --help`, which must answer with the sweep usage
// and the spec's format (and exit 0); so must sweep-merge.
TEST(CommandLine, SweepHelpDescribesTheCommandAndTheSpec) {
  for (const char* command : {"sweep", "sweep-merge"}) {
    const Output o = run({command, "--help"});
    EXPECT_EQ(o.status, 0) << command << ": " << o.err;
    EXPECT_NE(o.out.find("acausim sweep SPEC.json --out DIR"), std::string::npos) << o.out;
    EXPECT_NE(o.out.find("the spec (JSON)"), std::string::npos) << o.out;
    EXPECT_NE(o.out.find("linspace"), std::string::npos) << o.out;
  }
  // and the chain's describe reports what the explicit elimination left to the integrator
  const Output d = run({"describe", "chain", "--param", "n=3"});
  EXPECT_EQ(d.status, 0) << d.err;
  EXPECT_NE(d.out.find("integrator unknowns:     6 (0 algebraic)"), std::string::npos) << d.out;
}

// --solver (issue 17): the integrator of the run, in the summary; a bad name, rk4 without a
// step: usage errors; an ODE integrator on a model with algebraic unknowns: a failure (1)
// naming them and pointing to ida.
TEST(CommandLine, SolverOption) {
  const std::string json = temporary("solver.json");
  Output o = run({"run", "bouncing_ball", "--t-end", "1", "--solver", "cvode-bdf", "--summary", json});
  ASSERT_EQ(o.status, 0) << o.err;
  const std::string summary = readWholeFile(json);
  EXPECT_NE(summary.find("\"integrator\": \"cvode-bdf\""), std::string::npos) << summary;
  EXPECT_NE(summary.find("\"right_hand_side_evaluations\""), std::string::npos);
  o = run({"run", "bouncing_ball", "--t-end", "1", "--solver", "rk4", "--fixed-step", "1e-3", "--quiet"});
  EXPECT_EQ(o.status, 0) << o.err;
  o = run({"run", "bouncing_ball", "--solver", "euler"});
  EXPECT_EQ(o.status, 2);
  EXPECT_NE(o.err.find("--solver must be one of ida, cvode-bdf, cvode-adams, arkode-erk, rk4, got 'euler'"), std::string::npos) << o.err;
  o = run({"run", "bouncing_ball", "--solver", "rk4"});
  EXPECT_EQ(o.status, 2);
  EXPECT_NE(o.err.find("--fixed-step"), std::string::npos) << o.err;
  o = run({"run", "pendulum_cartesian", "--t-end", "0.1", "--solver", "arkode-erk"});
  EXPECT_EQ(o.status, 1);
  EXPECT_NE(o.err.find("the integrator arkode-erk integrates ODEs only"), std::string::npos) << o.err;
  EXPECT_NE(o.err.find("lambda"), std::string::npos) << o.err;
  EXPECT_NE(o.err.find("Use --solver ida"), std::string::npos) << o.err;
  EXPECT_NE(run({"--help"}).out.find("--solver ida|cvode-bdf|cvode-adams|arkode-erk|rk4"), std::string::npos);
  EXPECT_NE(run({"workprecision", "--help"}).out.find("--reference-rtol"), std::string::npos);
}
