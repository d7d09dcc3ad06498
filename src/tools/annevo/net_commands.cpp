// annevo net info|step|prune|render: networks saved as Graphviz .dot files
// (thesis 5.3.1 NNInput/NNOutput; file format in docs/dot-format.md).
//   info    counts (and the input and output names, if any) as one JSON object
//   step    reset, then one timestep per --input vector; one output line each
//   prune   thesis prune(): drop hidden neurons off every input->output path
//   render  dot layout to PNG, SVG or laid-out dot (format from the extension)
//   export  dependency-free C99 (PREFIX.h, PREFIX.c) for microcontrollers
// Every output file is written atomically (temporary file, then rename) and
// replaces only a regular file (docs/files.md).
// Mistakes (unreadable file, bad number, wrong count, unknown extension) throw
// annevo::UserError, which main() prints with exit code 2.
#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "ann/c_export.h"
#include "ann/nn_io.h"
#include "ann/rtnn.h"
#include "annevo/error.h"
#include "annevo/files.h"
#include "cli.h"
#include "commands.h"

namespace annevo::tool {

namespace {

// One --input occurrence, "a,b,c", as exactly `expected` finite numbers.
std::vector<double> parseInputVector(const std::string& text, std::size_t expected, std::size_t occurrence,
                                     const std::string& netPath) {
  const std::string which = "--input #" + std::to_string(occurrence) + " '" + text + "'";
  std::vector<double> values;
  if (!text.empty()) {
    std::size_t start = 0;
    while (true) {
      const std::size_t comma = text.find(',', start);
      const std::string item = text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
      const auto value = ann::parseFinite(item);
      if (!value)
        throw UserError(which + ": value " + std::to_string(values.size() + 1) + " '" + item +
                        "' is not a finite number (expected comma-separated numbers like 0.5,-1,2e-3)");
      values.push_back(*value);
      if (comma == std::string::npos) break;
      start = comma + 1;
    }
  }
  if (values.size() != expected)
    throw UserError(which + " has " + std::to_string(values.size()) + " values, but the network " + netPath + " has " +
                    std::to_string(expected) + " inputs");
  return values;
}

std::string formatOutputs(const std::vector<double>& out) {
  std::string line;
  char buf[40];
  for (std::size_t i = 0; i < out.size(); ++i) {
    if (i > 0) line += ',';
    std::snprintf(buf, sizeof buf, "%.17g", out[i]);
    line += buf;
  }
  return line;
}

void addInfo(CLI::App& net) {
  auto* cmd = net.add_subcommand("info", "Print the neuron and link counts of a network as one JSON object");
  auto path = std::make_shared<std::string>();
  cmd->add_option("NET", *path, "Network file (.dot, docs/dot-format.md)")->required()->check(cli::fileName());
  cmd->callback([path] {
    ann::NeuronNames names;
    const ann::RTNN rtnn = ann::NNInput::readFromFile(*path, &names);
    nlohmann::ordered_json j;
    j["inputs"] = rtnn.incount();
    j["outputs"] = rtnn.outcount();
    j["hidden"] = rtnn.hiddencount();
    j["links"] = rtnn.linkcount();
    if (!names.inputs.empty()) j["input_names"] = names.inputs;
    if (!names.outputs.empty()) j["output_names"] = names.outputs;
    std::cout << j.dump() << "\n";
  });
}

void addStep(CLI::App& net) {
  auto* cmd = net.add_subcommand(
      "step",
      "Reset the network's states, run one timestep per --input vector and print each output vector on its own "
      "line (comma-separated, %.17g)");
  auto path = std::make_shared<std::string>();
  auto inputs = std::make_shared<std::vector<std::string>>();
  cmd->add_option("NET", *path, "Network file (.dot)")->required()->check(cli::fileName());
  cmd->add_option("--input,-i", *inputs,
                  "Input vector of one timestep, comma-separated (as many values as the network has inputs); "
                  "repeat for more timesteps. Negative first value: --input=-1,2")
      ->required()
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  cmd->callback([path, inputs] {
    ann::RTNN rtnn = ann::NNInput::readFromFile(*path);
    // Parse every vector before running, so a bad one prints nothing.
    std::vector<std::vector<double>> vectors;
    for (std::size_t k = 0; k < inputs->size(); ++k)
      vectors.push_back(parseInputVector((*inputs)[k], rtnn.incount(), k + 1, *path));
    rtnn.resetNeuronStates();
    std::vector<double> out(rtnn.outcount());
    std::string text;
    for (const auto& in : vectors) {
      rtnn.timestep(in, out);
      text += formatOutputs(out) + "\n";
    }
    std::cout << text;
  });
}

void addPrune(CLI::App& net) {
  auto* cmd = net.add_subcommand(
      "prune",
      "Remove the hidden neurons that are not on a path from an input to an output (thesis prune()) and save the "
      "result; prints the counts as JSON");
  auto path = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  cmd->add_option("NET", *path, "Network file (.dot)")->required()->check(cli::fileName());
  cmd->add_option("-o,--output", *out, "Pruned network file to write (.dot)")->required()->check(cli::fileName());
  cmd->callback([path, out] {
    annevo::checkOutputFile(*out, "-o");  // before the work (docs/files.md)
    ann::NeuronNames names;
    ann::RTNN rtnn = ann::NNInput::readFromFile(*path, &names);
    const std::size_t removed = rtnn.prune();
    ann::NNOutput::outputToFile(rtnn, *out, "dot", false, names);
    nlohmann::ordered_json j;
    j["removed"] = removed;
    j["hidden"] = rtnn.hiddencount();
    j["links"] = rtnn.linkcount();
    std::cout << j.dump() << "\n";
  });
}

void addRender(CLI::App& net) {
  auto* cmd = net.add_subcommand(
      "render", "Lay the network out with Graphviz dot and write a picture: OUT.png, OUT.svg, or OUT.dot (laid out)");
  auto path = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  cmd->add_option("NET", *path, "Network file (.dot)")->required()->check(cli::fileName());
  cmd->add_option("-o,--output", *out, "Picture to write; the extension (.png, .svg, .dot) picks the format")
      ->required()
      ->check(cli::fileName());
  cmd->callback([path, out] {
    const auto format = ann::NNOutput::formatFromExtension(*out);
    if (!format)
      throw UserError("cannot tell the picture format from the file name (expected an extension .png, .svg or .dot)",
                      *out);
    annevo::checkOutputFile(*out, "-o");  // before the layout (docs/files.md)
    ann::NeuronNames names;
    const ann::RTNN rtnn = ann::NNInput::readFromFile(*path, &names);
    ann::NNOutput::outputToFile(rtnn, *out, *format, /*layout=*/true, names);
  });
}

void addExport(CLI::App& net) {
  auto* cmd = net.add_subcommand(
      "export",
      "Write the network as dependency-free C99 for a microcontroller: DIR/PREFIX.h and DIR/PREFIX.c with "
      "PREFIX_reset and PREFIX_step (docs/real-robot.md)");
  struct Args {
    std::string path, prefix, type = "double", timing = "latched", dir;
  };
  auto args = std::make_shared<Args>();
  cmd->add_option("NET", args->path, "Network file (.dot)")->required()->check(cli::fileName());
  cmd->add_option("--prefix", args->prefix, "C identifier that prefixes every exported name and the file names")
      ->required();
  cmd->add_option("--type", args->type, "Number type: double (bit-identical to net step), float or q16")
      ->capture_default_str();
  cmd->add_option("--input-timing", args->timing,
                  "latched (as net step: neurons fed by an input see it one timestep later) or immediate")
      ->capture_default_str();
  cmd->add_option("-o,--output", args->dir, "Existing folder to write PREFIX.h and PREFIX.c into")
      ->required()
      ->check(cli::fileName());
  cmd->callback([args] {
    ann::CExportOptions options;
    options.prefix = args->prefix;
    const auto type = ann::parseCNumberType(args->type);
    if (!type) throw UserError("--type '" + args->type + "' is not a number type (expected double, float or q16)");
    options.type = *type;
    const auto timing = ann::parseInputTiming(args->timing);
    if (!timing)
      throw UserError("--input-timing '" + args->timing + "' is not an input timing (expected latched or immediate)");
    options.timing = *timing;
    if (const std::string bad = ann::checkCPrefix(args->prefix); !bad.empty())
      throw UserError(bad + " (--prefix '" + args->prefix + "')");
    const ann::RTNN rtnn = ann::NNInput::readFromFile(args->path);
    ann::writeCExport(ann::exportC(rtnn, options, args->path), args->dir, args->prefix);
  });
}

}  // namespace

void registerNetCommands(CLI::App& app) {
  auto* net = app.add_subcommand("net", "Inspect, run, prune, render and export networks saved as Graphviz .dot files");
  net->require_subcommand(1);
  addInfo(*net);
  addStep(*net);
  addPrune(*net);
  addRender(*net);
  addExport(*net);
}

}  // namespace annevo::tool
