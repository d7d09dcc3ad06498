// NNOutput: RTNN -> Graphviz (thesis 5.3.1; schema in docs/dot-format.md).
//// Writing (NNOutput):
//  1. toDot() prints the canonical text directly: graph attributes, one
//     subgraph per neuron type (clusters for inputs and outputs, a plain
//     subgraph for hidden) holding its neurons in RTNN::neurons() order, then
//     the links in RTNN::links() order, each with its position (order).
//     Numbers are the shortest round-trip decimals of std::to_chars, so the
//     bytes depend only on the network (and the names of its inputs and
//     outputs). Invisible layout edges chain the inputs, and the outputs,
//     from the last to the first: with remincross=false, dot then draws each
//     group top to bottom in id order instead of shuffling it to save
//     crossings.
//  2. generateGraph() builds the same graph through the cgraph API; PNG, SVG and
//     laid-out dot are rendered from it with gvLayout("dot") + gvRenderData.
#include <graphviz/cgraph.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <mutex>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "ann/nn_io.h"
#include "annevo/error.h"
#include "dot_common.h"

namespace ann {

using dot::cstr;
using dot::graphvizMutex;
using dot::MessageCapture;
using dot::printable;

namespace {

// --- what a neuron and a link look like in the file ---------------------------

using Attributes = std::vector<std::pair<std::string, std::string>>;

// Display rounding for labels: three significant digits.
std::string rounded(double value) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", value);
  return buf;
}

// Inputs and outputs are clusters on one rank each, so each group is drawn
// together in a box (thesis 5.3.1 generateGraph()); the hidden neurons form a
// plain subgraph, free to sit on whatever rank their links give them (a
// hidden cluster is one box and, with recurrent links, spreads over the
// inputs' and outputs' ranks).
const char* clusterName(NeuronType t) {
  switch (t) {
    case NeuronType::Input: return "cluster_inputs";
    case NeuronType::Output: return "cluster_outputs";
    case NeuronType::Hidden: return "hidden";
  }
  return "hidden";
}

// Graph attributes: the format's data, then the layout.
Attributes graphAttributes(const RTNN& net) {
  return {{"annevo_format", std::to_string(kDotFormatVersion)},
          {"incount", std::to_string(net.incount())},
          {"outcount", std::to_string(net.outcount())},
          {"rankdir", "LR"},
          {"newrank", "true"},
          {"remincross", "false"},
          {"ranksep", "1.1"},
          {"nodesep", "0.35"},
          {"fontname", "Helvetica"},
          {"fontsize", "11"}};
}

Attributes clusterAttributes(NeuronType t) {
  switch (t) {
    case NeuronType::Input:
      return {{"label", "inputs"}, {"rank", "same"}, {"style", "rounded,dashed"}, {"color", "#4a7ab5"}};
    case NeuronType::Output:
      return {{"label", "outputs"}, {"rank", "same"}, {"style", "rounded,dashed"}, {"color", "#b5534a"}};
    case NeuronType::Hidden: return {};  // a plain subgraph: hidden neurons spread over the ranks between
  }
  return {};
}

// Per-type node look (cluster-local node defaults in toDot, per node in
// generateGraph; both render the same).
Attributes nodeStyle(NeuronType t) {
  switch (t) {
    case NeuronType::Input:
      return {{"shape", "box"}, {"style", "rounded,filled"}, {"fillcolor", "#d6e6f7"}};
    case NeuronType::Output:
      return {{"shape", "doublecircle"}, {"style", "filled"}, {"fillcolor", "#f7dcd6"}};
    case NeuronType::Hidden: return {{"shape", "circle"}, {"style", "filled"}, {"fillcolor", "#eeeeee"}};
  }
  return {};
}

// Node data (exact) and label (display): the name, else the id, plus
// activation and a rounded threshold for neurons that compute. A hidden neuron
// also carries its position among the hidden neurons (`hiddenOrder`), which
// Graphviz tools that rewrite the file do not keep.
Attributes nodeAttributes(const Neuron& n, std::size_t hiddenOrder, const std::string& name) {
  std::string label = name.empty() ? std::to_string(n.id) : name;
  if (n.type != NeuronType::Input) {
    label += "\\n";
    label += toString(n.activation);
    if (n.theta != 0.0) label += "\\nθ=" + rounded(n.theta);
  }
  Attributes attrs{{"type", std::string(toString(n.type))},
                   {"activation", std::string(toString(n.activation))},
                   {"theta", formatExact(n.theta)}};
  if (n.type == NeuronType::Hidden) attrs.emplace_back("order", std::to_string(hiddenOrder));
  if (!name.empty()) attrs.emplace_back("name", name);
  attrs.emplace_back("label", label);
  return attrs;
}

// The name of neuron `index` of `net` in `names` ("" for hidden or unnamed).
const std::string& nameOf(const RTNN& net, const NeuronNames& names, std::size_t index) {
  static const std::string none;
  if (index < net.incount()) return index < names.inputs.size() ? names.inputs[index] : none;
  index -= net.incount();
  if (index < net.outcount()) return index < names.outputs.size() ? names.outputs[index] : none;
  return none;
}

void checkNames(const RTNN& net, const NeuronNames& names) {
  if (!names.inputs.empty() && names.inputs.size() != net.incount())
    throw std::invalid_argument("NeuronNames: " + std::to_string(names.inputs.size()) + " input names for " +
                                std::to_string(net.incount()) + " inputs");
  if (!names.outputs.empty() && names.outputs.size() != net.outcount())
    throw std::invalid_argument("NeuronNames: " + std::to_string(names.outputs.size()) + " output names for " +
                                std::to_string(net.outcount()) + " outputs");
  std::unordered_map<std::string_view, int> seen;
  for (const auto* list : {&names.inputs, &names.outputs})
    for (const std::string& n : *list) {
      if (n.empty()) continue;
      if (auto problem = neuronNameProblem(n)) throw std::invalid_argument("NeuronNames: '" + n + "' " + *problem);
      if (++seen[n] > 1) throw std::invalid_argument("NeuronNames: '" + n + "' names two neurons");
    }
}

// The layout edges of one group (inputs or outputs): ids from the last to the
// first, so that dot's rankdir=LR draws the first on top.
std::vector<std::pair<int, int>> layoutChain(const RTNN& net, NeuronType t) {
  if (t == NeuronType::Hidden) return {};
  const int first = t == NeuronType::Input ? 0 : static_cast<int>(net.incount());
  const int count = static_cast<int>(t == NeuronType::Input ? net.incount() : net.outcount());
  std::vector<std::pair<int, int>> chain;
  for (int k = count - 1; k > 0; --k) chain.emplace_back(first + k, first + k - 1);
  return chain;
}

const Attributes& layoutEdgeAttributes() {
  static const Attributes attrs{{"style", "invis"}, {"annevo_layout", "order"}};
  return attrs;
}

// Link data (exact weight w, position order) and look: rounded label, blue
// for excitatory, red for inhibitory links, thicker for larger |w|.
Attributes edgeAttributes(const Link& l, std::size_t order) {
  const double magnitude = std::fabs(l.weight);
  const double pen = 0.6 + 2.4 * std::min(magnitude, 4.0) / 4.0;
  char penText[16];
  std::snprintf(penText, sizeof penText, "%.2f", pen);
  const bool negative = std::signbit(l.weight);
  return {{"order", std::to_string(order)},
          {"w", formatExact(l.weight)},
          {"label", rounded(l.weight)},
          {"color", negative ? "#c0392b" : "#2e5d9a"},
          {"fontcolor", negative ? "#c0392b" : "#2e5d9a"},
          {"penwidth", penText}};
}

// DOT double-quoted string.
std::string quoted(const std::string& value) {
  std::string out = "\"";
  for (char c : value) {
    if (c == '"') out += '\\';
    out += c;
  }
  out += '"';
  return out;
}

void appendAttributes(std::string& out, const Attributes& attrs) {
  out += '[';
  for (std::size_t i = 0; i < attrs.size(); ++i) {
    if (i > 0) out += ", ";
    out += attrs[i].first;
    out += '=';
    out += quoted(attrs[i].second);
  }
  out += ']';
}

void setAll(void* object, const Attributes& attrs) {
  for (const auto& [name, value] : attrs) agsafeset(object, cstr(name.c_str()), cstr(value.c_str()), cstr(""));
}

}  // namespace

std::string NNOutput::toDot(const RTNN& net, const NeuronNames& names) {
  checkNames(net, names);
  std::string out;
  out.reserve(200 + 120 * net.neuroncount() + 110 * net.linkcount());
  out += "// annevo network (RTNN), file format " + std::to_string(kDotFormatVersion) + ": see docs/dot-format.md.\n";
  out += "// Exact values are in theta (neurons) and w (links); labels are rounded for display.\n";
  out += "digraph rtnn {\n  graph ";
  appendAttributes(out, graphAttributes(net));
  out += ";\n  node [fontname=\"Helvetica\", fontsize=\"11\"];\n";
  out += "  edge [fontname=\"Helvetica\", fontsize=\"9\", arrowsize=\"0.7\"];\n";
  for (NeuronType type : {NeuronType::Input, NeuronType::Output, NeuronType::Hidden}) {
    out += "  subgraph ";
    out += clusterName(type);
    out += " {\n";
    if (const Attributes sub = clusterAttributes(type); !sub.empty()) {
      out += "    graph ";
      appendAttributes(out, sub);
      out += ";\n";
    }
    out += "    node ";
    appendAttributes(out, nodeStyle(type));
    out += ";\n";
    const std::size_t firstHidden = net.incount() + net.outcount();
    for (std::size_t i = 0; i < net.neurons().size(); ++i) {
      const Neuron& n = net.neurons()[i];
      if (n.type != type) continue;
      out += "    " + std::to_string(n.id) + ' ';
      appendAttributes(out, nodeAttributes(n, i - std::min(i, firstHidden), nameOf(net, names, i)));
      out += ";\n";
    }
    for (const auto& [from, to] : layoutChain(net, type)) {
      out += "    " + std::to_string(from) + " -> " + std::to_string(to) + ' ';
      appendAttributes(out, layoutEdgeAttributes());
      out += ";\n";
    }
    out += "  }\n";
  }
  const auto& links = net.links();
  for (std::size_t k = 0; k < links.size(); ++k) {
    out += "  " + std::to_string(links[k].from) + " -> " + std::to_string(links[k].to) + ' ';
    appendAttributes(out, edgeAttributes(links[k], k));
    out += ";\n";
  }
  out += "}\n";
  return out;
}

GraphPtr NNOutput::generateGraph(const RTNN& net, const NeuronNames& names) {
  checkNames(net, names);
  std::lock_guard<std::recursive_mutex> lock(graphvizMutex());
  GraphPtr g(agopen(cstr("rtnn"), Agdirected, nullptr));
  if (!g) throw std::runtime_error("Graphviz could not create a graph");
  Agraph_t* root = g.get();
  for (const auto& [name, value] : graphAttributes(net))
    agattr(root, AGRAPH, cstr(name.c_str()), cstr(value.c_str()));
  agattr(root, AGNODE, cstr("fontname"), cstr("Helvetica"));
  agattr(root, AGNODE, cstr("fontsize"), cstr("11"));
  agattr(root, AGEDGE, cstr("fontname"), cstr("Helvetica"));
  agattr(root, AGEDGE, cstr("fontsize"), cstr("9"));
  agattr(root, AGEDGE, cstr("arrowsize"), cstr("0.7"));
  // One subgraph per neuron type, created in the order inputs, outputs,
  // hidden; each neuron is first created inside its own subgraph.
  std::vector<Agnode_t*> nodes(net.neuroncount(), nullptr);
  for (NeuronType type : {NeuronType::Input, NeuronType::Output, NeuronType::Hidden}) {
    Agraph_t* sub = agsubg(root, cstr(clusterName(type)), 1);
    setAll(sub, clusterAttributes(type));
    const Attributes style = nodeStyle(type);
    for (std::size_t i = 0; i < net.neurons().size(); ++i) {
      const Neuron& n = net.neurons()[i];
      if (n.type != type) continue;
      const std::string name = std::to_string(n.id);
      nodes[i] = agnode(sub, cstr(name.c_str()), 1);
      setAll(nodes[i], nodeAttributes(n, i - std::min(i, net.incount() + net.outcount()), nameOf(net, names, i)));
      setAll(nodes[i], style);
    }
    for (const auto& [from, to] : layoutChain(net, type)) {
      Agedge_t* e = agedge(sub, nodes[net.indexOf(from)], nodes[net.indexOf(to)], nullptr, 1);
      setAll(e, layoutEdgeAttributes());
    }
  }
  const auto& links = net.links();
  for (std::size_t k = 0; k < links.size(); ++k) {
    Agedge_t* e = agedge(root, nodes[net.indexOf(links[k].from)], nodes[net.indexOf(links[k].to)], nullptr, 1);
    setAll(e, edgeAttributes(links[k], k));
  }
  return g;
}

std::optional<std::string> NNOutput::formatFromExtension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char ch) { return std::tolower(ch); });
  if (ext == ".dot" || ext == ".gv") return std::string("dot");
  if (ext == ".png") return std::string("png");
  if (ext == ".svg") return std::string("svg");
  return std::nullopt;
}

std::string NNOutput::outputToBuffer(const RTNN& net, std::string_view format, bool layout, const NeuronNames& names) {
  if (format != "dot" && format != "png" && format != "svg")
    throw annevo::UserError("unknown output format '" + printable(format) + "' (expected dot, png or svg)");
  if (format == "dot" && !layout) return toDot(net, names);
  std::lock_guard<std::recursive_mutex> lock(graphvizMutex());
  MessageCapture capture;
  GraphPtr g = generateGraph(net, names);
  return detail::layoutAndRender(g.get(), std::string(format), [&] { return capture.messages; });
}

namespace detail {
// Without nn_render.cpp (the robot build links no libgvc): no pictures.
__attribute__((weak)) std::string layoutAndRender(Agraph_t*, const std::string& format,
                                                  const std::function<std::string()>&) {
  throw annevo::UserError("this program was built without the Graphviz layout library (libgvc); it cannot write " +
                          format + " pictures, only .dot files");
}
}  // namespace detail

void NNOutput::outputToFile(const RTNN& net, const std::string& path, std::string_view format, bool layout,
                            const NeuronNames& names) {
  if (format != "dot" && format != "png" && format != "svg")
    throw annevo::UserError("unknown output format '" + printable(format) + "' (expected dot, png or svg)", path);
  writeFileAtomically(path, outputToBuffer(net, format, layout, names));
}

}  // namespace ann
