// Work-precision measurement (apps/workprecision, issue 17): the error measurement against a
// hand-computed case, the reference file reader, the tolerance ranges, the measurement and
// its CSV (one row per integrator and tolerance with finite numbers; a refusal with its
// reason), the diagram's data, and `acausim workprecision` end to end through the program.

#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "acausim/apps/workprecision/ResultCsv.h"
#include "acausim/apps/workprecision/SolutionError.h"
#include "acausim/apps/workprecision/WorkPrecision.h"
#include "acausim/apps/workprecision/WorkPrecisionDiagram.h"
#include "acausim/engine/io/CsvWriter.h"
#include "acausim/models/BuiltinModels.h"
#include "tests/TestFiles.h"

using acausim::test_support::readWholeFile;

using namespace acausim;
using namespace acausim::workprecision;

namespace {

ResultTable table(const std::vector<std::string>& names, const std::vector<std::vector<double>>& rows) {
  ResultTable t;
  std::vector<OutputColumn> columns;
  for (const auto& n : names) columns.push_back({n, ""});
  t.begin(columns);
  for (const auto& r : rows) t.row(r[0], std::vector<double>(r.begin() + 1, r.end()));
  return t;
}

std::string temporary(const std::string& name) {
  return ::testing::TempDir() + "acausim_wp_" + std::to_string(::getpid()) + "_" + name;
}

std::vector<std::vector<std::string>> readCsv(const std::string& path) {
  std::vector<std::vector<std::string>> rows;
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    std::vector<std::string> fields;
    std::string field;
    bool quoted = false;
    for (char c : line) {
      if (c == '"') quoted = !quoted;
      else if (c == ',' && !quoted) {
        fields.push_back(field);
        field.clear();
      } else field += c;
    }
    fields.push_back(field);
    rows.push_back(fields);
  }
  return rows;
}

double finiteNumber(const std::string& text) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  EXPECT_TRUE(!text.empty() && *end == '\0' && std::isfinite(v)) << "'" << text << "'";
  return v;
}

}  // namespace

// Grid 0, 0.5, 1 (dt 0.5, end 1). The result has an event pair at t = 0.25 that is not on the
// grid; the reference is on a finer grid (0.25) and is read at the grid instants.
//   errors a: (0.1, -0.2, 0.3), b: (0, 0.4, -0.1)
//   grid max 0.4, grid rms sqrt((0.01 + 0.04 + 0.09 + 0 + 0.16 + 0.01) / 6) = sqrt(0.31 / 6)
//   final (t = 1): max 0.3, rms sqrt((0.09 + 0.01) / 2) = sqrt(0.05)
TEST(SolutionError, HandComputedCase) {
  const ResultTable result = table({"a", "b", "c"}, {{0.0, 1.1, 2.0, 9},
                                                     {0.25, 5, 5, 9},
                                                     {0.25, 6, 6, 9},
                                                     {0.5, 0.8, 2.4, 9},
                                                     {1.0, 1.3, 1.9, 9}});
  const ResultTable reference = table({"b", "a"}, {{0.0, 2.0, 1.0}, {0.25, 0.0, 0.0}, {0.5, 2.0, 1.0}, {0.75, 0.0, 0.0}, {1.0, 2.0, 1.0}});
  const SolutionErrors e = solutionErrors(result, reference, {"a", "b"}, {0.0, 1.0, 0.5});
  EXPECT_EQ(e.gridInstants, 3);
  EXPECT_EQ(e.variables, 2);
  EXPECT_NEAR(e.gridMax, 0.4, 1e-15);
  EXPECT_NEAR(e.gridRms, std::sqrt(0.31 / 6), 1e-15);
  EXPECT_NEAR(e.finalMax, 0.3, 1e-15);
  EXPECT_NEAR(e.finalRms, std::sqrt(0.05), 1e-15);
  // a reference between its rows is interpolated linearly: at 0.5 from rows 0.25 and 0.75
  const ResultTable coarse = table({"a", "b"}, {{0.0, 1.0, 2.0}, {0.25, 1.0, 2.0}, {0.75, 3.0, 2.0}, {1.0, 1.0, 2.0}});
  EXPECT_NEAR(valueAt(coarse, 0, 0.5, 1e-9), 2.0, 1e-15);
  // a variable the reference lacks, or a result that ended early: a clear error
  EXPECT_THROW(solutionErrors(result, reference, {"c"}, {0.0, 1.0, 0.5}), std::invalid_argument);
  EXPECT_THROW(solutionErrors(table({"a", "b"}, {{0.0, 1, 2}, {0.5, 1, 2}}), reference, {"a"}, {0.0, 1.0, 0.5}), std::invalid_argument);
  // the grid: t0 + k dt and the end, also when dt does not divide the span
  EXPECT_EQ((OutputGrid{0.0, 1.0, 0.4}.instants()), (std::vector<double>{0.0, 0.4, 0.8, 1.0}));
}

// A published reference of one row at the end time (the DAE test set's form): the errors at
// the end only, and the test set's significant digits there.
//   at t = 1: a = 1.3 against 1.0 (e = 0.3, 1 + |ref| = 2), b = 1.9 against -2.0 (e = 3.9,
//   1 + |ref| = 3); digits = -log10(max(0.3 / 2, 3.9 / 3)) = -log10(1.3)
TEST(SolutionError, OneRowReferenceAtTheEndGivesEndErrorsAndDigits) {
  const ResultTable result = table({"a", "b"}, {{0.0, 1.1, 2.0}, {0.5, 0.8, 2.4}, {1.0, 1.3, 1.9}});
  const ResultTable reference = table({"a", "b"}, {{1.0, 1.0, -2.0}});
  const SolutionErrors e = solutionErrors(result, reference, {"a", "b"}, {0.0, 1.0, 0.5});
  EXPECT_NEAR(e.finalMax, 3.9, 1e-14);
  EXPECT_NEAR(e.finalRms, std::sqrt((0.09 + 3.9 * 3.9) / 2), 1e-14);
  EXPECT_NEAR(e.finalDigits, -std::log10(1.3), 1e-14);
  EXPECT_TRUE(std::isnan(e.gridMax) && std::isnan(e.gridRms));
  EXPECT_EQ(e.gridInstants, 0);
  // only a: -log10(0.3 / 2)
  EXPECT_NEAR(solutionErrors(result, reference, {"a"}, {0.0, 1.0, 0.5}).finalDigits, -std::log10(0.15), 1e-14);
  // an exact match scores the 16 digits of a double
  EXPECT_EQ(solutionErrors(result, table({"a"}, {{1.0, 1.3}}), {"a"}, {0.0, 1.0, 0.5}).finalDigits, 16.0);
  // the digits come with a reference on the grid too (the hand-computed case above: at t = 1
  // e_a = 0.3 against 1.0, e_b = -0.1 against 2.0)
  const ResultTable gridReference = table({"a", "b"}, {{0.0, 1.0, 2.0}, {0.5, 1.0, 2.0}, {1.0, 1.0, 2.0}});
  EXPECT_NEAR(solutionErrors(result, gridReference, {"a", "b"}, {0.0, 1.0, 0.5}).finalDigits, -std::log10(0.15), 1e-14);
  // a one-row reference elsewhere than the end time is refused
  EXPECT_THROW(solutionErrors(result, table({"a", "b"}, {{0.5, 1.0, 2.0}}), {"a"}, {0.0, 1.0, 0.5}), std::invalid_argument);
}

TEST(ResultCsv, ReadsWhatRunWritesAndNamesBadLines) {
  const std::string path = temporary("ref.csv");
  {
    CsvWriter writer(path);
    writer.begin({{"x", ""}, {"v", ""}});
    writer.row(0.0, {1.0, -2.5e-7});
    writer.row(0.5, {0.123456789012345, 3.0});
    writer.end();
  }
  const ResultTable t = readResultCsv(path);
  ASSERT_EQ(t.times().size(), 2u);
  EXPECT_EQ(t.columns()[1].name, "v");
  EXPECT_EQ(t.rows()[0][1], -2.5e-7);
  EXPECT_EQ(t.rows()[1][0], 0.123456789012345);
  std::ofstream(path) << "time,x\n0,1\n0.5,oops\n";
  try {
    readResultCsv(path);
    ADD_FAILURE() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path + ":3: 'oops' in column 'x' is not a number"), std::string::npos) << e.what();
  }
  std::ofstream(path) << "t,x\n";
  EXPECT_THROW(readResultCsv(path), std::runtime_error);
  EXPECT_THROW(readResultCsv(path + ".missing"), std::runtime_error);
}

TEST(WorkPrecision, ToleranceRangesAndLists) {
  const std::vector<double> range = parseTolerances("1e-3..1e-6");
  ASSERT_EQ(range.size(), 4u);
  EXPECT_DOUBLE_EQ(range[0], 1e-3);
  EXPECT_DOUBLE_EQ(range[3], 1e-6);
  EXPECT_EQ(parseTolerances("1e-4,3e-5"), (std::vector<double>{1e-4, 3e-5}));
  EXPECT_EQ(parseTolerances("1e-2..1e-2").size(), 1u);
  EXPECT_THROW(parseTolerances("2e-3..1e-6"), std::invalid_argument);
  EXPECT_THROW(parseTolerances("1e-3,-1"), std::invalid_argument);
  EXPECT_THROW(parseTolerances(""), std::invalid_argument);
}

// The measurement on the bouncing ball: one row per integrator and tolerance (RK4 per step),
// each with finite times, errors and counts; the errors fall with the tolerance; the cold
// runs go through the acausim program; the diagram has one curve per integrator.
TEST(WorkPrecision, OneRowPerIntegratorAndToleranceWithFiniteNumbers) {
  const auto* definition = models::findModel("bouncing_ball");
  const auto model = compileModel(*definition->build({}), {.name = "bouncing_ball"});
  ParameterValues parameters(model);
  SimulationOptions base = definition->defaults;
  base.endTime = 1.0;
  WorkPrecisionSettings settings;
  settings.integrators = {IntegratorKind::Ida, IntegratorKind::CvodeAdams, IntegratorKind::RungeKutta4};
  settings.tolerances = {1e-4, 1e-6, 1e-8};
  settings.fixedSteps = {1e-2, 1e-3};
  settings.runs = 3;
  settings.coldRuns = 1;
  settings.cold.program = ACAUSIM_BINARY;
  settings.cold.arguments = [](IntegratorKind integrator, double tolerance, double step) {
    auto text = [](double v) {
      std::ostringstream s;
      s.precision(17);
      s << v;
      return s.str();
    };
    std::vector<std::string> a{"run", "bouncing_ball", "--t-end", "1", "--solver", integratorName(integrator), "--quiet"};
    if (std::isfinite(tolerance)) a.insert(a.end(), {"--rtol", text(tolerance), "--atol", text(tolerance)});
    if (std::isfinite(step)) a.insert(a.end(), {"--fixed-step", text(step)});
    return a;
  };
  const WorkPrecisionTable t = measureWorkPrecision("bouncing_ball", model, parameters, base, settings);
  ASSERT_EQ(t.rows.size(), 3u + 3u + 2u);
  EXPECT_EQ(t.variables, (std::vector<std::string>{"h", "v"}));
  for (const WorkPrecisionRow& r : t.rows) {
    SCOPED_TRACE(std::string(integratorName(r.integrator)) + " " + std::to_string(r.tolerance) + " " + std::to_string(r.fixedStep));
    EXPECT_EQ(r.status, "ok") << r.message;
    EXPECT_GT(r.warmSeconds, 0);
    EXPECT_GT(r.coldSeconds, 0);
    EXPECT_EQ(r.warmRuns, 3);
    EXPECT_EQ(r.coldRuns, 1);
    EXPECT_TRUE(std::isfinite(r.errors.gridRms) && std::isfinite(r.errors.gridMax) && std::isfinite(r.errors.finalMax));
    EXPECT_GT(r.statistics.steps, 0);
    EXPECT_EQ(r.errors.gridInstants, 101);
    EXPECT_EQ(r.reference, r.integrator == IntegratorKind::Ida ? "cvode-bdf at 1e-12" : "ida at 1e-12");
  }
  // the ball's first impact is at 0.45 s: IDA's error falls by orders from 1e-4 to 1e-8
  EXPECT_LT(t.rows[2].errors.gridMax, 1e-2 * t.rows[0].errors.gridMax);
  // RK4 integrates the free flight (a quadratic in t) exactly and its root finding on the
  // cubic Hermite interpolant is exact too: rounding errors only, at either step
  EXPECT_LT(t.rows[6].errors.gridMax, 1e-10);
  EXPECT_LT(t.rows[7].errors.gridMax, 1e-10);
  const WorkPrecisionDiagram d = workPrecisionDiagram(t);
  ASSERT_EQ(d.curves.size(), 3u);
  EXPECT_EQ(d.curves[0].label, "ida");
  EXPECT_EQ(d.curves[0].error.size(), 3u);
  EXPECT_EQ(d.curves[2].tolerance, (std::vector<double>{1e-2, 1e-3}));
  EXPECT_TRUE(d.notes.empty());
  // the CSV: a header and one line per row, the same number of fields in each
  const std::string csv = workPrecisionCsv(t);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 1 + 8);
}

// A model the ODE integrators cannot take: their rows say why (the algebraic unknowns by
// name), IDA's run, with IDA as its own reference (CVODE BDF refuses the model too).
TEST(WorkPrecision, RefusedIntegratorSaysWhy) {
  const auto* definition = models::findModel("pendulum_cartesian");
  const auto model = compileModel(*definition->build({}), {.name = "pendulum_cartesian"});
  ParameterValues parameters(model);
  SimulationOptions base = definition->defaults;
  base.endTime = 0.5;
  WorkPrecisionSettings settings;
  settings.integrators = {IntegratorKind::Ida, IntegratorKind::ArkodeErk};
  settings.tolerances = {1e-5, 1e-7};
  settings.runs = 1;
  settings.coldRuns = 0;
  settings.variables = {"x", "y"};
  const WorkPrecisionTable t = measureWorkPrecision("pendulum_cartesian", model, parameters, base, settings);
  ASSERT_EQ(t.rows.size(), 4u);
  for (int k : {0, 1}) {
    EXPECT_EQ(t.rows[k].status, "ok") << t.rows[k].message;
    EXPECT_EQ(t.rows[k].reference, "ida at 1e-12");
    EXPECT_TRUE(std::isnan(t.rows[k].coldSeconds));
  }
  for (int k : {2, 3}) {
    EXPECT_EQ(t.rows[k].status, "refused");
    EXPECT_NE(t.rows[k].message.find("arkode-erk integrates ODEs only"), std::string::npos) << t.rows[k].message;
    EXPECT_NE(t.rows[k].message.find("lambda"), std::string::npos) << t.rows[k].message;
  }
  const WorkPrecisionDiagram d = workPrecisionDiagram(t);
  ASSERT_EQ(d.curves.size(), 1u);
  ASSERT_EQ(d.notes.size(), 1u);
  EXPECT_EQ(d.notes[0].rfind("arkode-erk: refused", 0), 0u) << d.notes[0];
  EXPECT_THROW(([&] {
                 WorkPrecisionSettings bad = settings;
                 bad.variables = {"nope"};
                 measureWorkPrecision("pendulum_cartesian", model, parameters, base, bad);
               }()),
               std::invalid_argument);
}

// `acausim workprecision` end to end (the program itself, so that its cold runs re-execute
// it): workprecision.csv with one row per integrator and tolerance, finite numbers in every
// numeric field; a reference file; a refusal said on stderr; bad arguments exit 2.
TEST(WorkPrecisionCommand, WritesTheCsvEndToEnd) {
  const std::string dir = temporary("cmd");
  const std::string log = temporary("cmd.log");
  const std::string command = std::string(ACAUSIM_BINARY) +
                              " workprecision bouncing_ball --t-end 1 --solvers ida,cvode-bdf,arkode-erk,rk4 --tolerances 1e-4..1e-6"
                              " --fixed-steps 1e-2,1e-3 --runs 2 --cold-runs 1 --out " + dir + " > " + log + " 2>&1";
  ASSERT_EQ(std::system(command.c_str()), 0) << readWholeFile(log);
  const auto rows = readCsv(dir + "/workprecision.csv");
  ASSERT_EQ(rows.size(), 1u + 3 * 3 + 2) << readWholeFile(dir + "/workprecision.csv");
  const std::vector<std::string>& header = rows[0];
  auto column = [&](const std::string& name) {
    return static_cast<std::size_t>(std::find(header.begin(), header.end(), name) - header.begin());
  };
  for (const char* name : {"solver", "tolerance", "fixed_step", "status", "warm_seconds", "cold_seconds", "grid_error_rms", "grid_error_max",
                           "final_error_max", "steps", "residual_evaluations", "jacobian_evaluations", "right_hand_side_evaluations", "reference"})
    ASSERT_LT(column(name), header.size()) << name;
  std::map<std::string, int> perSolver;
  for (std::size_t i = 1; i < rows.size(); ++i) {
    const auto& r = rows[i];
    ASSERT_EQ(r.size(), header.size());
    SCOPED_TRACE(r[column("solver")] + " " + r[column("tolerance")] + r[column("fixed_step")]);
    EXPECT_EQ(r[column("status")], "ok");
    ++perSolver[r[column("solver")]];
    for (const char* name : {"warm_seconds", "cold_seconds", "grid_error_rms", "grid_error_max", "final_error_max", "final_error_rms", "steps",
                             "residual_evaluations", "jacobian_evaluations"})
      finiteNumber(r[column(name)]);
    EXPECT_GT(finiteNumber(r[column("warm_seconds")]), 0);
    if (r[column("solver")] == "rk4") finiteNumber(r[column("fixed_step")]);
    else finiteNumber(r[column("tolerance")]);
  }
  EXPECT_EQ(perSolver, (std::map<std::string, int>{{"ida", 3}, {"cvode-bdf", 3}, {"arkode-erk", 3}, {"rk4", 2}}));
  // the diagram: an SVG with a series group per integrator (apps/pictures/Plot.h names them)
  const std::string svg = readWholeFile(dir + "/workprecision.svg");
  ASSERT_NE(svg.find("<svg"), std::string::npos);
  for (const char* name : {"ida", "cvode-bdf", "arkode-erk", "rk4"})
    EXPECT_NE(svg.find("data-name=\"" + std::string(name) + "\""), std::string::npos) << name;
  EXPECT_NE(svg.find("log10 of error"), std::string::npos);

  // a reference file written by run
  const std::string reference = temporary("ref.csv"), dir2 = temporary("cmd2");
  ASSERT_EQ(std::system((std::string(ACAUSIM_BINARY) + " run bouncing_ball --t-end 1 --rtol 1e-12 --atol 1e-12 --quiet --out " + reference).c_str()), 0);
  ASSERT_EQ(std::system((std::string(ACAUSIM_BINARY) + " workprecision bouncing_ball --t-end 1 --solvers cvode-adams --tolerances 1e-6 --runs 1"
                         " --cold-runs 0 --vars h --quiet --reference " + reference + " --out " + dir2 + " > " + log + " 2>&1").c_str()),
            0)
      << readWholeFile(log);
  const auto rows2 = readCsv(dir2 + "/workprecision.csv");
  ASSERT_EQ(rows2.size(), 2u);
  EXPECT_EQ(rows2[1][column("reference")], reference);
  EXPECT_EQ(rows2[1][column("variables")], "h");
  EXPECT_LT(finiteNumber(rows2[1][column("grid_error_max")]), 1e-3);

  // an integrator that cannot take the model: its rows say why, and so does stderr
  const std::string dir3 = temporary("cmd3");
  ASSERT_EQ(std::system((std::string(ACAUSIM_BINARY) + " workprecision pendulum_cartesian --t-end 0.5 --solvers ida,cvode-bdf --tolerances 1e-5"
                         " --runs 1 --cold-runs 0 --out " + dir3 + " > " + log + " 2>&1").c_str()),
            0);
  const std::string said = readWholeFile(log);
  EXPECT_NE(said.find("cvode-bdf refused: the integrator cvode-bdf integrates ODEs only"), std::string::npos) << said;
  const auto rows3 = readCsv(dir3 + "/workprecision.csv");
  ASSERT_EQ(rows3.size(), 3u);
  EXPECT_EQ(rows3[2][column("status")], "refused");
  EXPECT_NE(rows3[2][column("message")].find("lambda"), std::string::npos);
  EXPECT_EQ(rows3[2][column("warm_seconds")], "");

  // bad command lines
  for (const std::string& args : std::vector<std::string>{" workprecision bouncing_ball --solvers ida,cvode", " workprecision bouncing_ball --tolerances 1e-3..oops --out " + dir3,
                                 " workprecision bouncing_ball --solvers rk4 --out " + dir3, " workprecision bouncing_ball"}) {
    const int status = std::system((std::string(ACAUSIM_BINARY) + args + " > " + log + " 2>&1").c_str());
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 2) << args << ": " << readWholeFile(log);
  }
  std::filesystem::remove_all(dir);
  std::filesystem::remove_all(dir2);
  std::filesystem::remove_all(dir3);
}
