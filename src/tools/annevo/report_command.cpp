// annevo report PATH -o report.html [--figures DIR] [--winners DIR]: one
// self-contained HTML page about a swarmsim run, a folder of runs, or a
// benchmark / experiment JSON (report::writeReport; docs/report.md).
#include <iostream>
#include <memory>

#include "cli.h"
#include "commands.h"
#include "report/report.h"

namespace annevo::tool {

void registerReportCommand(CLI::App& app) {
  auto o = std::make_shared<report::ReportOptions>();
  CLI::App* sub = app.add_subcommand(
      "report",
      "Write one self-contained HTML page (charts, best networks, replay) about a swarmsim run folder, a folder of "
      "runs, or the --json of annevo benchmark / experiment");
  sub->add_option("PATH", o->input, "Run folder, folder of runs, or benchmark/experiment JSON")
      ->required()
      ->check(cli::fileName());
  sub->add_option("-o,--output", o->output, "The HTML file to write")->required()->check(cli::fileName());
  sub->add_option("--figures", o->figuresDir,
                  "Also write every chart as DIR/NAME.svg and DIR/NAME.png (DIR's parent must exist)")
      ->check(cli::fileName());
  sub->add_option("--winners", o->winnersDir,
                  "Pole benchmarks: the folder of --save-winners (default: the one the JSON names)")
      ->check(cli::fileName());
  sub->add_option("--pole-actions", o->poleActions, "Pole benchmarks: actions of the winner to animate (0.02 s each)")
      ->capture_default_str()
      ->check(CLI::Range(std::uint64_t{1}, std::uint64_t{100000}));
  sub->callback([o] {
    for (const std::string& path : report::writeReport(*o)) std::cout << path << "\n";
  });
}

}  // namespace annevo::tool
