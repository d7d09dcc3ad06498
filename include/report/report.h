// report — `annevo report PATH -o report.html` (docs/report.md): one
// self-contained HTML page about a run, opened offline. Scripts, styles, data
// and pictures are inlined; nothing is fetched when the page is viewed.
//
//   1. Read PATH (inputs.h): a swarmsim run folder, a folder of runs, or the
//      JSON of `annevo benchmark` / `annevo experiment`.
//   2. Charts as SVG (charts.h): fitness over simulated time and over
//      evaluations (per robot, for the swarm, a band over runs), or for
//      benchmarks the evaluations to solve per row beside the thesis's figures
//      and the fraction of runs solved over evaluations.
//   3. The best networks as SVG (Graphviz, inputs and outputs named).
//   4. The replay: the scene of `swarmsim --scene-every K`, or for a pole
//      task the cart and poles of a saved winner, re-simulated with the tasks
//      library (PoleBalancingTask::trajectory), drawn by the page's script.
//   5. The page, and with --figures the charts as SVG and PNG (librsvg), are
//      written atomically; every check on the output happens before.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace report {

struct ReportOptions {
  std::string input;                 // PATH
  std::string output;                // the HTML file
  std::string figuresDir;            // "" = no figures
  std::string winnersDir;            // pole benchmarks: winner-seed-N.dot files ("" = as the JSON says)
  std::uint64_t poleActions = 3000;  // actions of the winner's trajectory to animate (0.02 s each)
};

struct Figure {
  std::string name;  // file stem, e.g. "fitness_time"
  std::string svg;
};

struct Report {
  std::string title;
  std::string html;
  std::vector<Figure> figures;
};

// Steps 1-4: the page in memory. annevo::UserError for bad input.
Report buildReport(const ReportOptions& options);

// Checks the output paths, builds the report, writes the page (and the
// figures). Returns what was written, one path a line.
std::vector<std::string> writeReport(const ReportOptions& options);

// PNG of an SVG document at its own size times `scale` (librsvg + cairo);
// std::runtime_error if librsvg cannot read it.
std::string svgToPng(const std::string& svg, double scale = 2.0);

}  // namespace report
