// `acausim gait MODEL --report DIR` (apps/cli/GaitReport.h, apps/pictures/GaitPage.h) on the
// rigid rimless wheel: the files are there, the page's multipliers, fixed point and period
// are the JSON's (the data attributes carry 17 digits, as the JSON), every inline SVG is
// well-formed XML (a strict reader written for the tests, tests/apps/pictures/XmlCheck.h),
// the complex plane has one dot per multiplier and the unit circle, the convergence plot one
// point per iterate, nothing is loaded from elsewhere, and the page opens offline in headless
// Chromium with its script marking success (skipped, with a message, where Chromium is not
// installed).
#include <gtest/gtest.h>

#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "acausim/apps/cli/CommandLine.h"
#include "acausim/models/BuiltinModels.h"
#include "tests/apps/pictures/XmlCheck.h"
#include "tests/apps/pictures/HeadlessBrowser.h"
#include "tests/TestFiles.h"

using acausim::test_support::readWholeFile;

using acausim::test_browser::capture;
using acausim::test_browser::findChromium;

namespace {



// Plain string search: GCC 12's regular-expression header warns -Wmaybe-uninitialized in
// sanitizer builds. The tags that begin with `start`, each as its text up to '>'.
std::vector<std::string> tagsStartingWith(const std::string& text, const std::string& start) {
  std::vector<std::string> tags;
  for (std::size_t at = text.find(start); at != std::string::npos; at = text.find(start, at + 1))
    tags.push_back(text.substr(at, text.find('>', at) - at));
  return tags;
}

// The value of attribute="..." in a tag, or "".
std::string valueIn(const std::string& tag, const std::string& attribute) {
  const std::string key = " " + attribute + "=\"";
  const std::size_t at = tag.find(key);
  if (at == std::string::npos) return "";
  const std::size_t begin = at + key.size();
  return tag.substr(begin, tag.find('"', begin) - begin);
}

std::string attributeOf(const std::string& dom, const std::string& id, const std::string& attribute) {
  const std::size_t at = dom.find("id=\"" + id + "\"");
  if (at == std::string::npos) return "";
  const std::size_t open = dom.rfind('<', at);
  return valueIn(dom.substr(open, dom.find('>', at) - open), attribute);
}

using acausim::test_xml::Element;

}  // namespace

TEST(GaitReport, RimlessWheelPageHasTheJsonsNumbersWellFormedPicturesAndOpensOffline) {
  const std::string dir = ::testing::TempDir() + "acausim_gait_report_" + std::to_string(::getpid());
  std::filesystem::remove_all(dir);
  std::ostringstream out, err;
  const int status = acausim::cli::runCommandLine(acausim::models::builtinModels(),
                                                  {"acausim", "gait", "rimless_wheel_rigid", "--report", dir, "--quiet"}, out, err);
  ASSERT_EQ(status, 0) << err.str();
  for (const char* file : {"report.html", "gait.json", "period.csv", "period.csv.run.json", "period.html"})
    ASSERT_TRUE(std::filesystem::exists(dir + "/" + file)) << file;
  const nlohmann::json j = nlohmann::json::parse(readWholeFile(dir + "/gait.json"));
  const std::string page = readWholeFile(dir + "/report.html");

  // The multipliers' rows, in order, with the JSON's values.
  std::vector<std::array<double, 3>> rows;
  for (const std::string& tag : tagsStartingWith(page, "<tr class=\"multiplier\""))
    rows.push_back({std::stod(valueIn(tag, "data-re")), std::stod(valueIn(tag, "data-im")), std::stod(valueIn(tag, "data-modulus"))});
  ASSERT_EQ(rows.size(), j["multipliers"].size());
  ASSERT_EQ(rows.size(), 1u);
  for (std::size_t k = 0; k < rows.size(); ++k) {
    EXPECT_EQ(rows[k][0], j["multipliers"][k]["re"].get<double>()) << k;  // 17 digits both: the same double
    EXPECT_EQ(rows[k][1], j["multipliers"][k]["im"].get<double>()) << k;
    EXPECT_EQ(rows[k][2], j["multipliers"][k]["modulus"].get<double>()) << k;
  }
  // ... shown as text too, to 8 digits.
  char shown[40];
  std::snprintf(shown, sizeof shown, "%.8g", j["multipliers"][0]["re"].get<double>());
  EXPECT_NE(page.find(std::string(">") + shown + "<"), std::string::npos) << shown;
  // The period and the fixed point.
  const std::string period = attributeOf(page, "gait-period", "data-value");
  ASSERT_FALSE(period.empty());
  EXPECT_EQ(std::stod(period), j["period"].get<double>());
  EXPECT_NE(page.find("id=\"gait-stable\" data-value=\"true\""), std::string::npos);
  EXPECT_TRUE(j["stable"].get<bool>());
  const std::vector<std::string> fixed = tagsStartingWith(page, "<tr class=\"fixed-point\"");
  for (const std::string& tag : fixed)
    EXPECT_EQ(std::stod(valueIn(tag, "data-value")), j["fixed_point"][valueIn(tag, "data-name")].get<double>()) << tag;
  EXPECT_EQ(fixed.size(), j["fixed_point"].size());

  // Every inline SVG well-formed; the complex plane and the convergence plot by their content.
  const std::vector<Element> svgs = acausim::test_xml::inlineSvgs(page);
  ASSERT_GE(svgs.size(), 3u);  // plane, convergence, at least one plot of the period
  const Element* plane = nullptr;
  const Element* convergence = nullptr;
  for (const Element& svg : svgs) {
    if (svg.attribute("id") == "multiplier-plane") plane = &svg;
    if (svg.attribute("id") == "convergence-plot") convergence = &svg;
  }
  ASSERT_TRUE(plane && convergence);
  // One filled dot per multiplier, one ring for the trivial one; the unit circle a closed polyline.
  const std::size_t circles = acausim::test_xml::countElements(*plane, [](const Element& e) { return e.name == "circle"; });
  EXPECT_EQ(circles, j["multipliers"].size() + 1);
  EXPECT_EQ(acausim::test_xml::countElements(*plane, [](const Element& e) { return e.name == "polyline"; }), 1u);
  const std::size_t iterates = j["convergence"]["deviations"].size();
  EXPECT_GE(acausim::test_xml::countElements(*convergence, [](const Element& e) { return e.name == "circle"; }), iterates);
  // Self-contained: no src attributes, no links out; the one link is the period's report.
  EXPECT_EQ(page.find(" src="), std::string::npos);
  const std::vector<std::string> links = tagsStartingWith(page, "<a ");
  for (const std::string& tag : links) EXPECT_EQ(valueIn(tag, "href"), "period.html");
  EXPECT_EQ(links.size(), 1u);
  EXPECT_EQ(page.find("href=\"http"), std::string::npos);

  const std::string chromium = findChromium();
  if (chromium.empty()) GTEST_SKIP() << "Chromium is not installed (scripts/common.sh installs it): the page is not opened in a browser";
  const std::string command = "timeout 180 " + chromium +
                              " --headless --no-sandbox --disable-gpu --disable-background-networking --disable-component-update --disable-sync"
                              " --no-first-run --user-data-dir=" + dir + "/profile";
  int code = 0;
  const std::string dom = capture(command + " --virtual-time-budget=2000 --dump-dom file://" + dir + "/report.html", code);
  ASSERT_EQ(code, 0) << "chromium --dump-dom failed";
  EXPECT_EQ(attributeOf(dom, "gait-status", "data-ok"), "1") << "the page's script did not finish";
  EXPECT_EQ(attributeOf(dom, "gait-status", "data-multipliers"), std::to_string(j["multipliers"].size()));
  EXPECT_EQ(attributeOf(dom, "gait-status", "data-svgs"), std::to_string(svgs.size()));
  std::filesystem::remove_all(dir);
}
