// annevo::cli — what both command-line programs (annevo, swarmsim) share.
//
//  - runMain(): parses the command line, runs it, and maps every outcome to an
//    exit code in one place: 0 success (also --help), 2 a user's mistake (a
//    bad flag, file or parameter; the message names it), 3 an internal error.
//  - Flags: options declared by ParamSpecs (name max_evaluations is the flag
//    --max-evaluations), parsed by the parameter layer, so a flag has the same
//    syntax and ranges as the same key in a scenario or an experiment file
//    (docs/parameters.md).
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "annevo/params.h"

namespace annevo::cli {

// Exit codes of both programs.
inline constexpr int kExitUserError = 2;
inline constexpr int kExitInternalError = 3;

// `text` with control characters other than newline and tab (an ANSI escape
// sequence's ESC, a carriage return) written as \xHH, so that a file name or
// value quoted in a message cannot drive the terminal.
std::string terminalSafe(const std::string& text);

// Parses argv into `app` and calls `run` (which may be empty when the app's
// subcommand callbacks do the work); prints "PROGRAM: MESSAGE" for errors
// (terminalSafe).
int runMain(const std::string& program, CLI::App& app, int argc, char** argv, const std::function<int()>& run = {});

// A check for options that name a file or a folder: an empty name ("--json
// \"\"") is refused instead of meaning "not given".
CLI::Validator fileName();

class Flags {
 public:
  // Adds one option per spec to `app`; required specs are required options.
  Flags(CLI::App& app, std::vector<ParamSpec> specs);
  Flags(const Flags&) = delete;
  Flags& operator=(const Flags&) = delete;

  // The given flags parsed and checked, defaults filled in (UserError).
  ParamSet parse() const;
  // The given flags as text, by spec name.
  ParamMap given() const;
  // The option of spec `name` (e.g. to add excludes()).
  CLI::Option* option(const std::string& name) const { return options_.at(name); }

  // "max_evaluations" -> "--max-evaluations".
  static std::string flagName(const std::string& name);

 private:
  std::vector<ParamSpec> specs_;
  std::map<std::string, std::string> text_;
  std::map<std::string, CLI::Option*> options_;
};

}  // namespace annevo::cli
