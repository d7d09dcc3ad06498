// annevo — command-line tool: networks, algorithms, benchmarks, experiments, reports.
#include <cstdio>
#include <exception>
#include <iostream>

#include "annevo/error.h"
#include "commands.h"

int main(int argc, char** argv) {
  CLI::App app{"annevo: evolve recurrent neural networks (RTNN) and compare the algorithms"};
  app.require_subcommand(1);
  app.set_help_all_flag("--help-all", "Print the help of every command");
  annevo::tool::registerNetCommands(app);
  annevo::tool::registerEvoCommands(app);
  annevo::tool::registerReportCommand(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const annevo::UserError& e) {
    std::cout.flush();
    std::cerr << "annevo: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cout.flush();
    std::cerr << "annevo: internal error: " << e.what() << "\n";
    return 3;
  }
  return 0;
}
