// annevo — command-line tool: networks, algorithms, benchmarks, experiments, reports.
#include "cli.h"
#include "commands.h"

int main(int argc, char** argv) {
  CLI::App app{"annevo: evolve recurrent neural networks (RTNN) and compare the algorithms"};
  app.require_subcommand(1);
  app.set_help_all_flag("--help-all", "Print the help of every command");
  annevo::tool::registerNetCommands(app);
  annevo::tool::registerEvoCommands(app);
  annevo::tool::registerReportCommand(app);
  return annevo::cli::runMain("annevo", app, argc, argv);
}
