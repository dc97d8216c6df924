// The public DAE test set as an exam (issue 18): every problem of tests/testset at
// rtol = atol = 1e-6 and 1e-10, its digits (mescd against the published reference
// solution) asserted at what was measured, less a margin of 0.3 for other compilers and
// libms; and the four findings of the issue, each with the test that failed before.
//
// Measured (GCC 12, Debian 12, Release; tests/testset + bench/testset_bench.cpp print the
// same numbers), digits at 1e-6 / 1e-10 and steps at 1e-10:
//   caraxis 3.74 / 6.79 (4,760 steps)        andrews 4.55 / 7.80 (1,483)
//   transamp 3.88 / 7.34 (33,594)            transamp_circuit 4.77 / 7.43 (5,422)
//   chemakzo 7.08 / 10.17 (705)              hires 5.95 / 9.96 (1,240)
//   rober_dae 8.15 / 10.21 (1,535)

#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "TestSetModels.h"
#include "TestSetProblem.h"
#include "acausim/apps/cli/CommandLine.h"
#include "acausim/apps/pictures/CsvTable.h"
#include "acausim/engine/compile/CompiledModel.h"
#include "acausim/engine/registry/ModelRegistry.h"
#include "acausim/engine/solve/ParameterValues.h"

namespace acausim::testset {
namespace {

const TestSetProblem& problem(const std::string& name) {
  static const std::vector<TestSetProblem> problems = [] {
    auto all = allProblems();
    all.push_back(transistorAmplifierCircuitInlineTransistor());
    return all;
  }();
  for (const auto& p : problems)
    if (p.name == name) return p;
  throw std::runtime_error("no problem " + name);
}

void expectDigits(const std::string& name, double tolerance, double atLeast) {
  const TestSetRun run = runProblem(problem(name), tolerance);
  ASSERT_TRUE(run.error.empty()) << name << " at " << tolerance << ": " << run.error;
  EXPECT_GE(run.digits, atLeast) << name << " at " << tolerance << " (" << run.report.statistics.steps << " steps)";
}

}  // namespace

// ---- digits per problem (measured value in the comment; asserted 0.3 below it) ----
TEST(TestSet, CarAxisDigits) {
  expectDigits("caraxis", 1e-6, 3.74 - 0.3);
  expectDigits("caraxis", 1e-10, 6.79 - 0.3);
}
TEST(TestSet, AndrewsSqueezerDigits) {
  expectDigits("andrews", 1e-6, 4.55 - 0.3);
  expectDigits("andrews", 1e-10, 7.80 - 0.3);
}
TEST(TestSet, TransistorAmplifierNodalDigits) {
  expectDigits("transamp", 1e-6, 3.88 - 0.3);
  expectDigits("transamp", 1e-10, 7.34 - 0.3);
}
// At 1e-10 this problem's digits move by more than the usual margin with the last bits of
// the start or a 10 % change of the tolerance: 6.74 to 7.80 over rtol 0.7e-10 ... 1.3e-10
// (7.43 at 1e-10 itself; 6.76 to 8.24 with another LU in the initialization), so its floor
// is the lowest of those, less 0.15.
TEST(TestSet, TransistorAmplifierCircuitDigits) {
  expectDigits("transamp_circuit", 1e-6, 4.77 - 0.3);
  expectDigits("transamp_circuit", 1e-10, 6.74 - 0.15);
}
TEST(TestSet, ChemicalAkzoNobelDigits) {
  expectDigits("chemakzo", 1e-6, 7.08 - 0.3);
  expectDigits("chemakzo", 1e-10, 10.17 - 0.3);
}
TEST(TestSet, HiresDigits) {
  expectDigits("hires", 1e-6, 5.95 - 0.3);
  expectDigits("hires", 1e-10, 9.96 - 0.3);
}
TEST(TestSet, RobertsonDaeDigits) {
  expectDigits("rober_dae", 1e-6, 8.15 - 0.3);
  expectDigits("rober_dae", 1e-10, 10.21 - 0.3);
}

// ---- (a) the squeezer at 1e-13 and 1e-14: the step collapsed at t = 3.7e-11 and the
// corrector failed at t = 2.3e-15 (measured now: 9.92 digits in 4,296 steps, 10.04 in 6,308).
TEST(TestSet, SqueezerAtThirteenAndFourteenDigitsTolerance) {
  expectDigits("andrews", 1e-13, 9.92 - 0.3);
  expectDigits("andrews", 1e-14, 10.04 - 0.3);
}

// ---- (b) the squeezer with all seven angles and velocities fixed at the published start
// (12 conditions more than its degrees of freedom): "no consistent initial point found
// after 100 Gauss-Newton iterations" before; now it starts where the one-degree-of-freedom
// start does and reaches the same digits.
TEST(TestSet, OverSpecifiedConsistentStartInitializes) {
  const TestSetRun all = runProblem(problem("andrews_all_fixed"), 1e-10);
  ASSERT_TRUE(all.error.empty()) << all.error;
  const TestSetRun one = runProblem(problem("andrews"), 1e-10);
  const std::vector<double>& a = all.results.rows().front();
  const std::vector<double>& b = one.results.rows().front();
  for (std::size_t k = 0; k < a.size(); ++k) EXPECT_NEAR(a[k], b[k], 1e-9 * (1.0 + std::fabs(b[k]))) << all.results.columns()[k].name;
  // At least as accurate: the two starts agree to 1e-9 and differ in their last bits, which
  // move the digits at 1e-10 by a few tenths either way (8.20 against 7.85 measured).
  EXPECT_GE(all.digits, one.digits - 0.3);
}

// ---- (c) the nodal amplifier: index 0 with 8 states before (4.2 M steps at 1e-10 in the
// issue; 1,532,863 steps measured here), now three combinations of node equations are
// algebraic, the index is 1, five node voltages are states, and 1e-10 takes 34 k steps.
TEST(TestSet, NodalAmplifierDependentRowsBecomeAlgebraic) {
  const auto root = problem("transamp").build();
  const auto model = compileModel(*root);
  EXPECT_EQ(model->differentialIndex(), 1);
  ASSERT_EQ(model->derivativeCombinations().size(), 3u);
  for (const auto& c : model->derivativeCombinations()) ASSERT_EQ(c.combined.size(), 2u);  // nodes 1+2, 4+5, 7+8
  const TestSetRun run = runProblem(problem("transamp"), 1e-10);
  ASSERT_TRUE(run.error.empty()) << run.error;
  EXPECT_EQ(run.report.initialStates.size(), 5u);
  EXPECT_LT(run.report.statistics.steps, 100000);
  EXPECT_GE(run.digits, 7.34 - 0.3);
}

TEST(TestSet, DescribeNamesTheCombinedEquations) {
  const ModelRegistry registry = testSetModels();
  std::ostringstream out, err;
  ASSERT_EQ(cli::runCommandLine(registry, {"acausim", "describe", "transamp"}, out, err), 0) << err.str();
  const std::string text = out.str();
  EXPECT_NE(text.find("differential index:      1"), std::string::npos) << text;
  EXPECT_NE(text.find("equations combined (dependent der() terms with constant coefficients): 3"), std::string::npos) << text;
  EXPECT_NE(text.find("\"node 2"), std::string::npos) << text;
  EXPECT_NE(text.find("+ 1 * \"node 1"), std::string::npos) << text;
  EXPECT_NE(text.find("+ 1 * \"node 7"), std::string::npos) << text;
}

// ---- (d) the explicit elimination on the circuit form. With the transistor currents as
// exponentials (issue 18's circuit) it took 2,651 steps and 1,069 convergence failures at
// 1e-4 against 681 and 159 without; now it steps aside by itself (one fallback) and the run
// costs about what the full system's does (measured 670 steps, 196 failures, 3.99 digits,
// against 617, 161, 3.24).
TEST(TestSet, EliminationStepsAsideWhereItsCorrectorKeepsFailing) {
  SimulationOptions off;
  off.explicitElimination = false;
  const TestSetRun with = runProblem(problem("transamp_circuit_inline"), 1e-4);
  const TestSetRun without = runProblem(problem("transamp_circuit_inline"), 1e-4, off);
  ASSERT_TRUE(with.error.empty() && without.error.empty()) << with.error << without.error;
  EXPECT_EQ(with.report.statistics.eliminationFallbacks, 1);
  EXPECT_LE(with.report.statistics.steps, 1.25 * without.report.statistics.steps);
  EXPECT_LE(with.report.statistics.convergenceFailures, 1.5 * without.report.statistics.convergenceFailures);
  EXPECT_GE(with.digits, without.digits - 0.5);
}

// With the library's transistor the elimination stays, and over the whole trajectory its
// states are as accurate as the full system's at the same tolerance (the largest error of
// the five capacitor voltages on a 1 ms grid against a 1e-12 run). Before, the reduced
// corrector was accepted after one iteration on a rate measured at earlier steps: 4.08
// digits against 4.40 at 1e-6 with 16 % more steps; measured now 4.84 against 4.50 in 1,269
// steps against 1,309. (What is computed from y' through the elimination, the voltages behind
// the capacitors, stays up to two digits less accurate at 1e-8..1e-10: bench/testset_bench.)
TEST(TestSet, EliminatedCircuitIsAsAccurateAsTheFullOne) {
  const auto root = problem("transamp_circuit").build();
  const auto model = compileModel(*root);
  auto run = [&](double tolerance, bool elimination, ResultTable& table) {
    SimulationOptions o;
    o.endTime = 0.2;
    o.outputInterval = 0.001;
    o.relativeTolerance = o.absoluteTolerance = tolerance;
    o.explicitElimination = elimination;
    o.outputStepping = OutputStepping::Interpolate;
    Simulation simulation(model, ParameterValues(model));
    return simulation.run(o, table);
  };
  ResultTable reference;
  run(1e-12, false, reference);
  auto digits = [&](const ResultTable& t) {
    double worst = 0;
    for (const char* name : {"c1.vc", "c2.vc", "c3.vc", "c4.vc", "c5.vc"}) {
      const int c = t.column(name);
      for (std::size_t r = 0; r < t.rows().size(); ++r)
        worst = std::max(worst, std::fabs(t.rows()[r][c] - reference.rows()[r][c]) / (1.0 + std::fabs(reference.rows()[r][c])));
    }
    return -std::log10(worst);
  };
  ResultTable with, without;
  const SimulationReport reduced = run(1e-6, true, with);
  const SimulationReport full = run(1e-6, false, without);
  EXPECT_EQ(reduced.statistics.eliminationFallbacks, 0);
  EXPECT_GE(digits(with), digits(without) - 0.2);
  EXPECT_LE(reduced.statistics.steps, 1.1 * full.statistics.steps);
}


// ---- the problems as a model registry (TestSetModels.h): the command line's workprecision
// against a published one-row reference scores the test set's digits as runProblem does (a
// second computation of mescd: apps/workprecision/SolutionError.cpp against TestSetRun.cpp),
// and run's summary carries them.
TEST(TestSet, WorkPrecisionAgainstThePublishedReference) {
  const std::string dir = ::testing::TempDir() + "acausim_testset_wp_" + std::to_string(::getpid());
  std::filesystem::create_directories(dir);
  writeReferenceCsv(problem("hires"), dir + "/hires.csv");
  const ModelRegistry registry = testSetModels();
  std::ostringstream out, err;
  ASSERT_EQ(cli::runCommandLine(registry,
                                {"acausim", "workprecision", "hires", "--solvers", "ida", "--tolerances", "1e-4..1e-6", "--runs", "1",
                                 "--cold-runs", "0", "--quiet", "--reference", dir + "/hires.csv", "--out", dir + "/wp"},
                                out, err),
            0)
      << err.str();
  const pictures::CsvTable csv = pictures::readCsvFile(dir + "/wp/workprecision.csv");
  const int digitsColumn = csv.find("final_digits"), toleranceColumn = csv.find("tolerance");
  ASSERT_GE(digitsColumn, 0);
  ASSERT_GE(toleranceColumn, 0);
  for (const auto& fields : csv.rows) {
    const double tolerance = std::stod(fields[static_cast<std::size_t>(toleranceColumn)]);
    const double digits = std::stod(fields[static_cast<std::size_t>(digitsColumn)]);
    const TestSetRun run = runProblem(problem("hires"), tolerance);
    EXPECT_NEAR(digits, run.digits, 1e-6) << "at " << tolerance;
    EXPECT_GT(digits, 3.0) << "at " << tolerance;
  }
  EXPECT_EQ(csv.rows.size(), 3u);
  // the diagram's x axis is the digits, not a log10 error
  std::ifstream svg(dir + "/wp/workprecision.svg");
  const std::string picture((std::istreambuf_iterator<char>(svg)), std::istreambuf_iterator<char>());
  EXPECT_NE(picture.find("significant digits at the end"), std::string::npos);
  // a grid error measure against a one-row reference is refused by name
  std::ostringstream out2, err2;
  EXPECT_EQ(cli::runCommandLine(registry,
                                {"acausim", "workprecision", "hires", "--solvers", "ida", "--tolerances", "1e-4", "--error", "grid-rms",
                                 "--reference", dir + "/hires.csv", "--out", dir + "/wp2"},
                                out2, err2),
            2);
  EXPECT_NE(err2.str().find("has one row"), std::string::npos) << err2.str();
  // run's summary: the digits against the reference
  std::ostringstream out3, err3;
  ASSERT_EQ(cli::runCommandLine(registry, {"acausim", "run", "hires", "--summary", dir + "/summary.json", "--quiet"}, out3, err3), 0)
      << err3.str();
  std::ifstream summary(dir + "/summary.json");
  const std::string json((std::istreambuf_iterator<char>(summary)), std::istreambuf_iterator<char>());
  EXPECT_NE(json.find("\"digits\""), std::string::npos) << json;
  std::filesystem::remove_all(dir);
}

}  // namespace acausim::testset
