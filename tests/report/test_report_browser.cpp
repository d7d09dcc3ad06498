// annevo report in a real browser (ctest label "browser"): reports of a real
// swarmsim run, a pole benchmark with saved winners and an experiment are
// opened in headless Chromium (Debian's chromium, over the DevTools pipe).
// Each test waits until the page's script has drawn, checks the console has
// no error, takes a screenshot and checks it is not blank and has many
// colours, and runs the replay for a few frames: the drawn robot (or cart)
// moves. Screenshots are kept in BUILD/report-screenshots/ to look at.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "browser.h"

namespace fs = std::filesystem;
using browsertest::analysePng;
using browsertest::Browser;
using nlohmann::json;

namespace {

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("annevo_test_report_browser_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

fs::path shots() {
  const fs::path dir = fs::path(ANNEVO_BINARY_DIR) / "report-screenshots";
  fs::create_directories(dir);
  return dir;
}

void run(const std::string& command) { ASSERT_EQ(std::system((command + " > /dev/null").c_str()), 0) << command; }

void save(const fs::path& path, const std::string& bytes) { std::ofstream(path, std::ios::binary) << bytes; }

// Opens the report, waits for its script, and checks the whole page's picture.
void openAndCheck(Browser& browser, const fs::path& html, const std::string& shotName) {
  browser.open("file://" + fs::absolute(html).string());
  ASSERT_TRUE(browser.waitFor("window.annevoReport && window.annevoReport.ready", std::chrono::seconds(30)))
      << "the report's script never finished";
  EXPECT_EQ(browser.evaluate("window.annevoReport.errors.length"), 0);
  const std::string png = browser.screenshot();
  save(shots() / (shotName + "-page.png"), png);
  const auto stats = analysePng(png);
  EXPECT_GE(stats.width, 1000);
  EXPECT_GT(stats.height, 600);
  EXPECT_GT(stats.colours, 64u) << "a report shows charts, networks and a replay in many colours";
  EXPECT_GT(stats.notBackground, 0.05) << "the page is (nearly) blank";
}

// A screenshot of the element with id `id`, checked like the page's.
void sectionShot(Browser& browser, const std::string& id, const std::string& shotName) {
  const json r = browser.evaluate("(() => { const e = document.getElementById('" + id +
                                  "'); e.scrollIntoView(); const b = e.getBoundingClientRect(); return [b.left + "
                                  "window.scrollX, b.top + window.scrollY, b.width, b.height]; })()");
  ASSERT_TRUE(r.is_array()) << id;
  const std::string png = browser.screenshot(r[0], r[1], r[2], r[3]);
  save(shots() / (shotName + ".png"), png);
  const auto stats = analysePng(png);
  EXPECT_GT(stats.colours, 16u) << id;
  EXPECT_GT(stats.notBackground, 0.02) << id;
}

void expectNoConsoleErrors(const Browser& browser) {
  for (const std::string& e : browser.errors()) ADD_FAILURE() << "browser console: " << e;
}

const std::string kAnnevo = ANNEVO_EXE;

}  // namespace

#ifdef SWARMSIM_EXE
// The shipped swarm scenario, 200 simulated seconds recorded every 10 ticks.
TEST(ReportInBrowser, SwarmsimRunShowsChartsNetworksAndAReplayThatMoves) {
  const fs::path dir = scratch("swarm");
  run(std::string(SWARMSIM_EXE) + " " + ANNEVO_SOURCE_DIR + "/scenarios/swarm_food_gathering.xml --seconds 200 " +
      "--scene-every 10 --quiet --output " + (dir / "run").string());
  run(kAnnevo + " report " + (dir / "run").string() + " -o " + (dir / "report.html").string());
  Browser browser(dir.string(), 1280, 900);
  openAndCheck(browser, dir / "report.html", "swarm");
  EXPECT_GE(browser.evaluate("window.annevoReport.charts"), 2);
  // Networks drawn with named inputs and outputs, in order.
  EXPECT_EQ(browser.evaluate("document.querySelectorAll('.netsvg svg').length"), 4);
  EXPECT_EQ(browser.evaluate("(() => { const t = document.querySelector('.netsvg').textContent; "
                             "return t.includes('ir0') && t.includes('food.left') && t.includes('wheel.right'); })()"),
            true);
  // The replay: every robot drawn; play moves them.
  ASSERT_EQ(browser.evaluate("window.annevoReport.replay.robots.length"), 4);
  const json before = browser.evaluate("window.annevoReport.replay.robotPixel('r0')");
  const json frame = browser.evaluate("window.annevoReport.replay.frame");
  const json drawn = browser.evaluate("window.annevoReport.replay.drawn");
  browser.evaluate(
      "document.getElementById('replay-speed').value = '100'; "
      "document.getElementById('replay-play').click()");
  ASSERT_TRUE(browser.waitFor("window.annevoReport.replay.drawn >= " + drawn.dump() +
                                  " + 5 && window.annevoReport.replay.frame > " + frame.dump() + " + 5",
                              std::chrono::seconds(20)));
  browser.evaluate("window.annevoReport.replay.pause()");
  const json after = browser.evaluate("window.annevoReport.replay.robotPixel('r0')");
  EXPECT_GT(std::hypot(after["x"].get<double>() - before["x"].get<double>(),
                       after["y"].get<double>() - before["y"].get<double>()),
            1.0)
      << "robot r0 was drawn at " << before << " and, some frames later, at " << after;
  // Eaten food: not drawn from the frame it was removed on.
  const json eaten = browser.evaluate("window.annevoReport.replay.removedObject()");
  if (eaten.is_object()) {
    browser.evaluate("window.annevoReport.replay.seek(" + eaten["died"].dump() + " - 1)");
    EXPECT_EQ(browser.evaluate("window.annevoReport.replay.objectsDrawn().includes(" + eaten["id"].dump() + ")"), true);
    browser.evaluate("window.annevoReport.replay.seek(" + eaten["died"].dump() + ")");
    EXPECT_EQ(browser.evaluate("window.annevoReport.replay.objectsDrawn().includes(" + eaten["id"].dump() + ")"),
              false);
  }
  browser.evaluate("window.annevoReport.replay.seek(Math.floor(window.annevoReport.replay.frames * 0.6))");
  sectionShot(browser, "replay", "swarm-replay");
  sectionShot(browser, "Best-networks", "swarm-networks");
  sectionShot(browser, "Fitness", "swarm-fitness");
  expectNoConsoleErrors(browser);
}
#endif

// A double-pole benchmark whose winners were saved: the report re-simulates
// the fastest winner and animates its cart and poles.
TEST(ReportInBrowser, PoleBenchmarkAnimatesTheWinnersCartAndPoles) {
  const fs::path dir = scratch("pole");
  run(kAnnevo + " benchmark --task dpv --algorithm eant --runs 3 --seed 1 --max-evaluations 20000 --threads 1 --json " +
      (dir / "bench.json").string() + " --save-winners " + (dir / "winners").string());
  run(kAnnevo + " report " + (dir / "bench.json").string() + " -o " + (dir / "report.html").string());
  Browser browser(dir.string(), 1280, 900);
  openAndCheck(browser, dir / "report.html", "pole");
  EXPECT_EQ(browser.evaluate("window.annevoReport.charts"), 3);  // box, solved fraction, trajectory
  EXPECT_EQ(browser.evaluate("document.querySelector('#pole').parentElement.textContent.includes('theta2_dot')"), true);
  const json before = browser.evaluate("window.annevoReport.pole.cartPixel()");
  browser.evaluate("document.getElementById('pole-speed').value = '20'; document.getElementById('pole-play').click()");
  ASSERT_TRUE(browser.waitFor("window.annevoReport.pole.frame > 100", std::chrono::seconds(20)));
  browser.evaluate("window.annevoReport.pole.pause()");
  const json after = browser.evaluate("window.annevoReport.pole.cartPixel()");
  EXPECT_NE(after["x"], before["x"]) << "the cart was drawn at the same place after "
                                     << "100 actions";
  sectionShot(browser, "pole", "pole-replay");
  expectNoConsoleErrors(browser);
}

// An experiment of two rows carrying the thesis's figures.
TEST(ReportInBrowser, ExperimentShowsBoxPlotsBesideTheThesis) {
  const fs::path dir = scratch("experiment");
  std::ofstream(dir / "exp.json") << R"({
    "title": "Single pole with velocities, two population sizes",
    "source": "made up for this test",
    "task": "spv", "algorithm": "neat", "runs": 4, "seed": 2, "max_evaluations": 20000,
    "columns": ["PopulationSize"],
    "rows": [
      {"params": {"PopulationSize": "50"}, "reference": {"min": 300, "max": 2500, "mean": 900, "median": 700}},
      {"params": {"PopulationSize": "150"}, "reference": {"min": 600, "max": 3000, "mean": 1500, "median": 1300}}
    ]})";
  run(kAnnevo + " experiment " + (dir / "exp.json").string() + " --threads 1 --json " + (dir / "out.json").string());
  run(kAnnevo + " report " + (dir / "out.json").string() + " -o " + (dir / "report.html").string());
  Browser browser(dir.string(), 1280, 900);
  openAndCheck(browser, dir / "report.html", "experiment");
  EXPECT_EQ(browser.evaluate("window.annevoReport.charts"), 2);
  EXPECT_EQ(browser.evaluate("document.querySelectorAll('svg.chart g.box').length"), 2);
  EXPECT_EQ(browser.evaluate("document.body.textContent.includes('thesis mean')"), true);
  sectionShot(browser, "Evaluations-to-solve", "experiment-charts");
  expectNoConsoleErrors(browser);
}
