// The annevo tool's command groups. Each registers its subcommands on the app;
// a command reports a user's mistake by throwing annevo::UserError, which
// main() prints to stderr with exit code 2.
#pragma once

#include <CLI/CLI.hpp>

namespace annevo::tool {

// annevo net info|step|prune|render (net_commands.cpp)
void registerNetCommands(CLI::App& app);
// annevo algorithms|benchmark|experiment (evo_commands.cpp); the command
// line goes into the run manifest.
void registerEvoCommands(CLI::App& app, int argc, const char* const* argv);
// annevo report (report_command.cpp)
void registerReportCommand(CLI::App& app);

}  // namespace annevo::tool
