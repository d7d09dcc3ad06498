// annevo — command-line tool: networks, algorithms, benchmarks, experiments, reports.
#include <string>

#include "cli.h"
#include "commands.h"
#include "distributed/cluster.h"

int main(int argc, char** argv) {
  CLI::App app{"annevo: evolve recurrent neural networks (RTNN) and compare the algorithms"};
  app.require_subcommand(1);
  app.set_help_all_flag("--help-all", "Print the help of every command");
  annevo::tool::registerNetCommands(app);
  annevo::tool::registerEvoCommands(app, argc, argv);
  annevo::tool::registerReportCommand(app);
  // Started by mpirun: benchmark and experiment spread their runs over the
  // ranks (docs/cluster.md); every other command runs on rank 0 alone.
  distributed::Cluster& cluster = distributed::Cluster::join(argc, argv);
  if (!cluster.root())
    for (CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; }))
      if (sub->get_name() != "benchmark" && sub->get_name() != "experiment")
        sub->preparse_callback([](std::size_t) { throw CLI::Success(); });
  const std::string program = cluster.root() ? "annevo" : "annevo (rank " + std::to_string(cluster.rank()) + ")";
  return cluster.leave(annevo::cli::runMain(program, app, argc, argv));
}
