// The picture commands end to end through the command line (apps/cli/PlotCommand.h,
// DrawCommand.h, ReportCommand.h): `run --out` leaves the run record beside the result;
// plot, draw and report read both; files are parsed back (SVG as XML, PNG decoded) and
// counted against the run's own numbers.

#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "acausim/apps/cli/CommandLine.h"
#include "acausim/apps/pictures/CsvTable.h"
#include "acausim/apps/pictures/PngRenderer.h"
#include "acausim/apps/pictures/RunRecord.h"
#include "acausim/models/BuiltinModels.h"
#include "tests/apps/pictures/XmlCheck.h"
#include "tests/apps/cli/InProcessCommand.h"
#include "tests/TestFiles.h"

using acausim::test_support::readWholeFile;

using acausim::test_xml::Element;
namespace pictures = acausim::pictures;

using acausim::test_cli::Output;
using acausim::test_cli::run;

namespace {


std::string temporary(const std::string& name) {
  return ::testing::TempDir() + "acausim_pictures_" + std::to_string(::getpid()) + "_" + name;
}

std::size_t countClass(const Element& root, const std::string& name, const std::string& cls) {
  return acausim::test_xml::countElements(root, [&](const Element& e) { return e.name == name && e.hasClass(cls); });
}

}  // namespace

TEST(PictureCommands, RunLeavesARecordAndPlotTakesUnitsAndEventsFromIt) {
  const std::string csv = temporary("ball.csv"), svg = temporary("ball.svg");
  ASSERT_EQ(run({"run", "bouncing_ball", "--t-end", "3", "--dt", "0.01", "--out", csv, "--quiet"}).status, 0);
  const pictures::RunRecord record = pictures::readRunRecord(csv + ".run.json");
  EXPECT_EQ(record.model, "bouncing_ball");
  ASSERT_NE(record.column("h"), nullptr);
  EXPECT_EQ(record.column("h")->unit, "m");
  EXPECT_TRUE(record.column("bounces")->discrete);
  std::size_t impacts = 0;
  for (const auto& e : record.events) impacts += e.description.rfind("impact", 0) == 0 ? 1 : 0;
  ASSERT_GE(impacts, 3u);  // 1 m drop, e = 0.8: impacts at 0.45, 1.17, 1.75, 2.21, ... s

  const Output o = run({"plot", csv, "--vars", "h", "--vars", "v,apex", "--out", svg});
  ASSERT_EQ(o.status, 0) << o.err;
  EXPECT_NE(o.out.find("3 series in 2 panels"), std::string::npos) << o.out;
  const Element root = acausim::test_xml::parseXml(readWholeFile(svg));
  EXPECT_EQ(countClass(root, "g", "plot-panel"), 2u);
  EXPECT_EQ(countClass(root, "g", "series"), 3u);
  std::set<std::string> texts;
  acausim::test_xml::forEachElement(root, [&](const Element& e) {
    if (e.name == "text") texts.insert(e.text);
  });
  EXPECT_TRUE(texts.count("h [m]")) << "the unit from the record";
  EXPECT_TRUE(texts.count("[m/s, m]"));
  EXPECT_TRUE(texts.count("impact (" + std::to_string(impacts) + ")")) << "the impacts, counted in the legend";
  // each impact is a dashed mark in each of the two panels
  std::size_t marks = 0;
  acausim::test_xml::forEachElement(root, [&](const Element& panel) {
    if (panel.name != "g" || !panel.hasClass("plot-panel")) return;
    marks += acausim::test_xml::countElements(panel, [](const Element& e) {
      return e.name == "line" && e.attribute("stroke-dasharray") == "3,3" && e.attribute("stroke") == "#be123c";
    });
  });
  EXPECT_EQ(marks, 2 * impacts);
}

TEST(PictureCommands, PlotWritesPngsAndPhasePortraitsAndNamesUnknownSeries) {
  const std::string csv = temporary("pendulum.csv"), png = temporary("phase.png");
  ASSERT_EQ(run({"run", "pendulum_cartesian", "--t-end", "2", "--out", csv, "--quiet"}).status, 0);
  const Output o = run({"plot", csv, "--vars", "y", "--vs", "x", "--out", png});
  ASSERT_EQ(o.status, 0) << o.err;
  const pictures::PngImage image = pictures::readPng(png);
  EXPECT_GT(image.width, 1000);
  EXPECT_GT(image.fractionDifferentFromCorner(), 0.02);
  EXPECT_GT(image.distinctColours(), 50);
  const Output typo = run({"plot", csv, "--vars", "lamda", "--out", temporary("x.svg")});
  EXPECT_EQ(typo.status, 2);
  EXPECT_NE(typo.err.find("no series 'lamda'; did you mean 'lambda'?"), std::string::npos) << typo.err;
  const Output extension = run({"plot", csv, "--out", temporary("x.pdf")});
  EXPECT_EQ(extension.status, 2);
  EXPECT_NE(extension.err.find(".svg or .png"), std::string::npos);
  const Output missing = run({"plot", temporary("absent.csv"), "--out", temporary("x.svg")});
  EXPECT_EQ(missing.status, 3);
  EXPECT_NE(missing.err.find("absent.csv"), std::string::npos) << missing.err;
}

TEST(PictureCommands, PlotReadsMatResultsWithTheirUnits) {
  const std::string mat = temporary("ball.mat"), svg = temporary("mat.svg");
  ASSERT_EQ(run({"run", "bouncing_ball", "--t-end", "1", "--out", mat, "--quiet"}).status, 0);
  std::filesystem::remove(mat + ".run.json");  // the units must come from the .mat file itself
  ASSERT_EQ(run({"plot", mat, "--vars", "v", "--out", svg, "--quiet"}).status, 0);
  EXPECT_NE(readWholeFile(svg).find(">v [m/s]</text>"), std::string::npos);
}

TEST(PictureCommands, DrawOverlaysPosesOfThePlanarChainAndAnimatesIt) {
  const std::string csv = temporary("chain.csv"), svg = temporary("chain.svg"), animation = temporary("chain_animation.svg");
  ASSERT_EQ(run({"run", "chain", "--param", "n=2", "--t-end", "1", "--dt", "0.1", "--out", csv, "--quiet"}).status, 0);
  const Output o = run({"draw", csv, "--every", "0.5", "--out", svg});
  ASSERT_EQ(o.status, 0) << o.err;
  EXPECT_NE(o.out.find("3 poses"), std::string::npos) << o.out;
  const Element root = acausim::test_xml::parseXml(readWholeFile(svg));
  // 3 poses x 2 links x 2 bars (to the centre, to the end): body segments in the body colour
  const std::size_t bars = acausim::test_xml::countElements(root, [](const Element& e) { return e.name == "line" && e.attribute("stroke") == "#1e293b"; });
  EXPECT_EQ(bars, 12u);
  // 3 poses x 2 joints
  const std::size_t joints = acausim::test_xml::countElements(root, [](const Element& e) {
    return e.name == "circle" && e.attribute("fill") == "#ffffff" && e.attribute("stroke") == "#1e293b";
  });
  EXPECT_EQ(joints, 6u);

  ASSERT_EQ(run({"draw", csv, "--animate", "--every", "0.1", "--out", animation, "--quiet"}).status, 0);
  const Element animated = acausim::test_xml::parseXml(readWholeFile(animation));
  EXPECT_EQ(countClass(animated, "g", "frame"), 11u);  // rows at 0, 0.1, ..., 1
  EXPECT_EQ(acausim::test_xml::countElements(animated, [](const Element& e) { return e.name == "animate"; }), 11u);

  const std::string png = temporary("chain.png");
  ASSERT_EQ(run({"draw", csv, "--side-by-side", "--out", png, "--quiet"}).status, 0);
  EXPECT_GT(pictures::readPng(png).fractionDifferentFromCorner(), 0.01);
  EXPECT_EQ(run({"draw", csv, "--animate", "--out", png}).status, 2);
}

TEST(PictureCommands, DrawSaysWhyAModelHasNoPicture) {
  const std::string csv = temporary("nodraw.csv");
  ASSERT_EQ(run({"run", "pendulum_cartesian", "--t-end", "0.1", "--out", csv, "--quiet"}).status, 0);
  const Output none = run({"draw", csv, "--out", temporary("nodraw.svg")});
  EXPECT_EQ(none.status, 2);
  EXPECT_NE(none.err.find("model 'pendulum_cartesian' declares no drawing"), std::string::npos) << none.err;
  std::filesystem::remove(csv + ".run.json");
  const Output noRecord = run({"draw", csv, "--out", temporary("nodraw.svg")});
  EXPECT_EQ(noRecord.status, 2);
  EXPECT_NE(noRecord.err.find(csv + ".run.json"), std::string::npos) << noRecord.err;
}

TEST(PictureCommands, ReportOfAModelWithoutDrawingPlotsItsOutputs) {
  const std::string csv = temporary("report.csv"), page = temporary("report.html");
  ASSERT_EQ(run({"run", "pendulum_cartesian", "--t-end", "1", "--out", csv, "--quiet"}).status, 0);
  const Output o = run({"report", csv, "--out", page});
  ASSERT_EQ(o.status, 0) << o.err;
  const std::string html = readWholeFile(page);
  const auto svgs = acausim::test_xml::inlineSvgs(html);
  // x, y, vx, vy, lambda: units m (x, y), m/s (vx, vy), lambda's own: three plots, five series
  std::size_t series = 0;
  for (const auto& s : svgs) series += countClass(s, "g", "series");
  EXPECT_EQ(series, 5u);
  EXPECT_EQ(svgs.size(), 3u);
  EXPECT_EQ(html.find("id=\"animation\""), std::string::npos);
  EXPECT_NE(html.find("declares no drawing"), std::string::npos);
  EXPECT_EQ(html.find("http://"), html.find("http://www.w3.org/2000/svg"));  // nothing fetched: the only URL is the SVG namespace
  EXPECT_EQ(html.find("https://"), std::string::npos);
  EXPECT_EQ(html.find("<script src"), std::string::npos);
}

TEST(PictureCommands, RunReportKeepsAFailedRunsPage) {
  const std::string dir = temporary("failed_report");
  const Output o = run({"run", "chain", "--param", "n=2", "--t-end", "5", "--max-steps", "20", "--report", dir});
  EXPECT_EQ(o.status, 1);
  ASSERT_TRUE(std::filesystem::exists(dir + "/results.csv"));
  ASSERT_TRUE(std::filesystem::exists(dir + "/report.html")) << o.err;
  const std::string html = readWholeFile(dir + "/report.html");
  EXPECT_NE(html.find("The run failed:"), std::string::npos);
  EXPECT_NE(html.find("badge failed"), std::string::npos);
  EXPECT_NE(html.find("id=\"animation\""), std::string::npos);  // the rows up to the failure, drawn
}

TEST(PictureCommands, SweepWritesItsSummaryPageBesideTheCsv) {
  const std::string dir = temporary("sweep"), spec = temporary("spec.json");
  std::ofstream(spec) << R"({"model": "mass_spring_damper", "sweep": {"damper.d": [0.1, 0.5, 2.0]}, "t_end": 2, "save": []})";
  const Output o = run({"sweep", spec, "--out", dir, "--jobs", "1", "--quiet"});
  ASSERT_EQ(o.status, 0) << o.err;
  const std::string html = readWholeFile(dir + "/summary.html");
  ASSERT_FALSE(html.empty());
  const pictures::CsvTable summary = pictures::readCsvFile(dir + "/summary.csv");
  const auto svgs = acausim::test_xml::inlineSvgs(html);
  // one plot per figure against the one axis, each with the three runs
  std::size_t numericFigures = 0;
  const int message = summary.find("message");
  for (int c = message + 1; c + 10 < static_cast<int>(summary.header.size()); ++c) {
    double v;
    numericFigures += pictures::parseNumber(summary.rows[0][c], v) ? 1 : 0;
  }
  EXPECT_EQ(svgs.size(), numericFigures);
  for (const auto& s : svgs) {
    std::size_t dots = 0;
    acausim::test_xml::forEachElement(s, [&](const Element& g) {
      if (g.name == "g" && g.hasClass("series")) dots += acausim::test_xml::countElements(g, [](const Element& e) { return e.name == "circle"; });
    });
    EXPECT_EQ(dots, 3u);
  }
}
