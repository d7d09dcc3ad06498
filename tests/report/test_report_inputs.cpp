// What annevo report reads (include/report/inputs.h) and the charts it draws
// (include/report/charts.h): RFC 4180 CSV, scene.jsonl, benchmark and
// experiment JSON, each broken file an error naming file and line.
#include <gtest/gtest.h>

#include <string>

#include "annevo/error.h"
#include "report/charts.h"
#include "report/inputs.h"

using report::parseCsv;
using report::parseScene;

namespace {

// The message of the UserError `f` throws ("" if it throws none).
template <class F>
std::string userError(F f) {
  try {
    f();
  } catch (const annevo::UserError& e) {
    return e.what();
  }
  return "";
}

// Two robots, a wall, food that is eaten at frame 2 and a new one placed.
const char* kScene =
    R"({"format":"annevo-scene","version":1,"scenario":"t.xml","time_step":0.01,"every":10,"seed":3,"floor":{"width":0.8,"length":0.6}}
{"tick":0,"t":0,"add":[{"id":0,"kind":"world","shape":"box","size":[0.84,0.02,0.08],"color":[0.5,0.3,0.2],"z":0.04,"pose":[0,0.31,0]},{"id":1,"kind":"robot","shape":"cylinder","size":[0.0375,0.0375,0.045],"color":[0.2,0.6,0.3],"z":0.03,"pose":[0,0,0],"name":"r,0","type":"epuck"}]}
{"tick":10,"t":0.1,"add":[{"id":2,"kind":"object","shape":"sphere","size":[0.015,0.015,0.015],"color":[0.5,0,0.5],"z":0.015,"pose":[0.1,0.1,0]}],"move":[[1,0.01,0,0.1]]}
{"tick":20,"t":0.2,"remove":[2],"add":[{"id":3,"kind":"object","shape":"sphere","size":[0.015,0.015,0.015],"color":[0.5,0,0.5],"z":0.015,"pose":[-0.2,0.1,0]}],"move":[[1,0.02,0.001,0.2]]}
)";

}  // namespace

TEST(ReportCsv, QuotedFieldsCommasQuotesAndCrlfFollowRfc4180) {
  const auto t = parseCsv("robot,fitness\r\n\"r,0\",1.5\r\n\"say \"\"hi\"\"\",2\r\n\"two\nlines\",3", "log.csv");
  ASSERT_EQ(t.rows.size(), 3u);
  EXPECT_EQ(t.rows[0][0], "r,0");
  EXPECT_EQ(t.rows[1][0], "say \"hi\"");
  EXPECT_EQ(t.rows[2][0], "two\nlines");
  EXPECT_EQ(t.lines, (std::vector<int>{2, 3, 4}));
  EXPECT_EQ(t.number(2, t.column("fitness")), 3.0);
}

TEST(ReportCsv, BrokenFilesNameTheFileAndLine) {
  EXPECT_EQ(userError([] { parseCsv("a,b\n1,2\n3\n", "log.csv"); }),
            "log.csv:3: a row of 1 fields; expected 2 as in the header");
  EXPECT_EQ(userError([] { parseCsv("a,b\n1,\"2\n", "log.csv"); }), "log.csv:2: a quoted field is not closed");
  EXPECT_EQ(userError([] { parseCsv("", "log.csv"); }), "log.csv: empty file; expected a CSV header line");
  const auto t = parseCsv("fitness\nNaN\n", "log.csv");
  EXPECT_EQ(userError([&] { t.number(0, 0); }), "log.csv:2: column 'fitness': 'NaN' is not a finite number");
  EXPECT_NE(userError([&] { t.column("time"); }).find("log.csv:1: no column 'time'"), std::string::npos);
}

TEST(ReportScene, BodiesLiveFromTheirFirstFrameToTheirRemoval) {
  const report::Scene s = parseScene(kScene, "scene.jsonl");
  EXPECT_EQ(s.scenario, "t.xml");
  EXPECT_EQ(s.every, 10u);
  EXPECT_EQ(s.floorLength, 0.6);
  ASSERT_EQ(s.times, (std::vector<double>{0, 0.1, 0.2}));
  ASSERT_EQ(s.bodies.size(), 4u);
  const report::SceneBody& robot = s.bodies[1];
  EXPECT_EQ(robot.name, "r,0");
  ASSERT_EQ(robot.track.size(), 3u);
  EXPECT_EQ(robot.track[2].frame, 2u);
  EXPECT_EQ(robot.track[2].yaw, 0.2);
  const report::SceneBody& eaten = s.bodies[2];
  EXPECT_EQ(eaten.born, 1u);
  EXPECT_EQ(eaten.died, std::optional<std::size_t>(2));
  EXPECT_EQ(s.bodies[3].born, 2u);
  EXPECT_FALSE(s.bodies[3].died);
  EXPECT_FALSE(s.bodies[0].died);  // the wall stays
}

TEST(ReportScene, BrokenLinesAreErrorsWithTheirLine) {
  const std::string header = std::string(kScene).substr(0, std::string(kScene).find('\n') + 1);
  EXPECT_EQ(userError([] { parseScene("{\"format\":\"x\"}\n", "s.jsonl"); }),
            "s.jsonl:1: expected the header {\"format\":\"annevo-scene\",\"version\":1,...} (swarmsim --scene-every)");
  EXPECT_EQ(userError([&] { parseScene(header + "{\"t\":0,\"remove\":[7]}\n", "s.jsonl"); }),
            "s.jsonl:2: \"remove\" names a body that is not there");
  EXPECT_EQ(userError([&] { parseScene(header + "{\"t\":0}\n{\"t\":0.1,\"move\":[[0,1,\"x\",0]]}\n", "s.jsonl"); }),
            "s.jsonl:3: expected [id, x, y, yaw] of a body that is there in \"move\"");
  EXPECT_NE(userError([&] { parseScene(header + "{\"t\":0,\n", "s.jsonl"); }).find("s.jsonl:2: invalid JSON"),
            std::string::npos);
  EXPECT_EQ(userError([&] { parseScene(header, "s.jsonl"); }), "s.jsonl: no frame after the header");
  EXPECT_EQ(userError([&] { parseScene(header + "{\"t\":1}\n{\"t\":0.5}\n", "s.jsonl"); }),
            "s.jsonl:3: frame time 0.5 s comes before the previous frame's (1 s)");
}

TEST(ReportCharts, NiceTicksAndLabels) {
  EXPECT_EQ(report::niceTicks(0, 10, 5), (std::vector<double>{0, 2, 4, 6, 8, 10}));
  EXPECT_EQ(report::niceTicks(-0.17, 0.06, 5), (std::vector<double>{-0.15, -0.1, -0.05, 0, 0.05}));
  EXPECT_EQ(report::tickText(12000), "12,000");
  EXPECT_EQ(report::tickText(0.25), "0.25");
  EXPECT_EQ(report::escapeXml("a<b & \"c\""), "a&lt;b &amp; &quot;c&quot;");
}

TEST(ReportCharts, ChartsAreStandaloneSvgWithEverySeriesAndTheSameBytesEachTime) {
  report::LineChart c;
  c.title = "Fitness <over> time";
  c.series.push_back({"r0 best", "#1f77b4", report::Series::Style::Step, 2, 1, false, {0, 1, 2}, {0, 1, 3}});
  c.series.push_back({"", "#ff7f0e", report::Series::Style::Points, 2, 0.5, false, {0, 1}, {1, 2}});
  c.bands.push_back({"band", "#444", {0, 2}, {0, 1}, {1, 3}});
  const std::string svg = report::renderSvg(c);
  EXPECT_EQ(svg.rfind("<svg xmlns=\"http://www.w3.org/2000/svg\" class=\"chart\" width=\"760\" height=\"360\"", 0), 0u);
  EXPECT_NE(svg.find("Fitness &lt;over&gt; time"), std::string::npos);
  EXPECT_NE(svg.find("<path class=\"series\" d=\"M"), std::string::npos);
  EXPECT_NE(svg.find("<path class=\"band\""), std::string::npos);
  EXPECT_NE(svg.find(">r0 best</text>"), std::string::npos);  // legend
  EXPECT_EQ(svg, report::renderSvg(c));
  report::BoxChart b;
  b.groups.push_back({"row 1", {100, 200, 300, 5000}, 150.0, 900.0, 400.0, 350.0, "4/5 solved"});
  b.logScale = true;
  const std::string box = report::renderSvg(b);
  EXPECT_NE(box.find("thesis (min-max)"), std::string::npos);
  EXPECT_NE(box.find(">10,000</text>"), std::string::npos);  // log axis up to the next power of ten
  EXPECT_NE(box.find(">4/5 solved</text>"), std::string::npos);
}
