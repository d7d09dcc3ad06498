// NNOutput / NNInput: RTNN <-> Graphviz (thesis 5.3.1; schema in docs/dot-format.md).
//
// Writing (NNOutput):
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
// Reading (NNInput):
//  1. Reject what cgraph cannot be trusted with: empty text, NUL bytes, edges
//     with a subgraph endpoint ("{a b} -> {c d}" creates |a|*|b| edges from a
//     few bytes, a memory bomb).
//  2. Parse with agread, capturing Graphviz's messages through agseterrf;
//     any message (error or warning) rejects the file with its line. Text
//     after the first graph is parsed too, so a second graph is reported, and
//     the scanner is reset so the next read starts clean.
//  3. Copy names and attributes into plain structs, close the graph, then
//     validate everything (types, counts, ids, activations, numbers, links
//     R1-R3, neuron and link order) and build the RTNN in that order.
// cgraph and gvc keep global state, so one recursive mutex guards every call.
#include "ann/nn_io.h"

#include <graphviz/cgraph.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <climits>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fcntl.h>
#include <filesystem>
#include <functional>
#include <mutex>
#include <stdexcept>
#include <sys/stat.h>
#include <unistd.h>
#include <unordered_map>
#include <utility>
#include <vector>

#include "annevo/error.h"

// cgraph's flex scanner (prefix "aag"): yylex_destroy frees the scanner's
// buffers and resets its globals, including the start condition. Exported by
// libcgraph but not declared in its headers.
extern "C" int aaglex_destroy(void);

namespace ann {

namespace detail {
// Lays `g` out with dot and renders it as `format` (png, svg, dot); messages()
// is what Graphviz reported. nn_render.cpp defines it with libgvc; the weak
// definition below (no pictures) is what a program without libgvc gets.
std::string layoutAndRender(Agraph_t* g, const std::string& format, const std::function<std::string()>& messages);
}  // namespace detail

namespace {

// --- the Graphviz lock and message capture -------------------------------------

std::recursive_mutex& graphvizMutex() {
  static std::recursive_mutex mutex;
  return mutex;
}

// Messages cgraph/gvc reported since the capture began (guarded by the lock).
std::string* capturedMessages = nullptr;

int captureMessage(char* message) {
  if (capturedMessages != nullptr && message != nullptr) capturedMessages->append(message);
  return 0;
}

// While alive: Graphviz's warnings and errors go to `messages` instead of
// stderr, and cgraph's error counter starts from zero. Restores both after.
class MessageCapture {
 public:
  MessageCapture() {
    capturedMessages = &messages;
    previousFunction_ = agseterrf(captureMessage);
    previousLevel_ = agseterr(AGWARN);
    agreseterrors();
  }
  ~MessageCapture() {
    agreseterrors();
    agseterr(previousLevel_);
    agseterrf(previousFunction_);
    capturedMessages = nullptr;
  }
  MessageCapture(const MessageCapture&) = delete;
  MessageCapture& operator=(const MessageCapture&) = delete;

  std::string messages;

 private:
  agusererrf previousFunction_ = nullptr;
  agerrlevel_t previousLevel_ = AGWARN;
};

// cgraph's API predates const.
char* cstr(const char* s) { return const_cast<char*>(s); }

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

// --- reading: plain copies of what cgraph parsed -------------------------------

struct RawNode {
  std::string name;
  std::optional<std::string> type, activation, theta, order, neuronName;  // nullopt: unset
  bool hasLinks = false;
};

struct RawEdge {
  std::string tail, head;
  std::optional<std::string> w, order, layout;
  unsigned long sequence = 0;  // creation order = order in the file
};

struct RawGraph {
  std::optional<std::string> format, incount, outcount;
  std::vector<RawNode> nodes;  // in file order
  std::vector<RawEdge> edges;
};

std::optional<std::string> valueOf(void* object, Agsym_t* sym) {
  if (sym == nullptr) return std::nullopt;
  const char* v = agxget(object, sym);
  if (v == nullptr || *v == '\0') return std::nullopt;
  return std::string(v);
}

// Control characters in text quoted back to the user become \xNN.
std::string printable(std::string_view text, std::size_t limit = 120) {
  std::string out;
  for (unsigned char c : text) {
    if (out.size() >= limit) {
      out += "...";
      break;
    }
    if (c < 0x20 || c == 0x7f) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", c);
      out += buf;
    } else {
      out += static_cast<char>(c);
    }
  }
  return out;
}

constexpr const char* kInputTag = "<annevo-input>";

// Turns Graphviz's first message ("Error: <annevo-input>: syntax error in line 3
// near ';'") into a UserError for `file` with the line.
[[noreturn]] void throwGraphvizMessage(const std::string& messages, const std::string& file) {
  std::string first = messages.substr(0, messages.find('\n'));
  int line = 0;
  const std::string marker = "in line ";
  if (auto at = first.find(marker); at != std::string::npos) {
    std::size_t digits = at + marker.size();
    std::size_t end = digits;
    while (end < first.size() && std::isdigit(static_cast<unsigned char>(first[end]))) ++end;
    if (end > digits && end - digits < 9) line = std::atoi(first.substr(digits, end - digits).c_str());
    std::size_t cut = at;
    if (cut > 0 && first[cut - 1] == ' ') --cut;
    first.erase(cut, end - cut);
  }
  for (const std::string& noise : {std::string("Error: "), std::string("Warning: "), std::string(kInputTag) + ": ",
                                   std::string(" of ") + kInputTag}) {
    if (auto at = first.find(noise); at != std::string::npos) first.erase(at, noise.size());
  }
  std::string message = "Graphviz: " + printable(first, 160);
  if (first.find("badly delimited number") != std::string::npos)
    message += " (put numbers with exponents in quotes: w=\"1e-05\")";
  throw annevo::UserError(message, file, line);
}

int lineAt(std::string_view text, std::size_t offset) {
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(offset), '\n'));
}

bool idChar(unsigned char c) { return std::isalnum(c) || c == '_' || c == '.' || c >= 0x80; }

// Step 1 of reading: rejects an edge whose endpoint is a subgraph
// ("} -> x", "x -> {", "x -> subgraph s {"). Skips comments, quoted and HTML
// strings; anything it cannot make sense of is left to cgraph's parser.
void rejectSubgraphEndpoints(std::string_view text, const std::string& file) {
  const std::size_t n = text.size();
  bool lastWasCloseBrace = false;
  bool afterEdgeOp = false;
  std::size_t opAt = 0;
  bool lineStart = true;
  auto fail = [&](std::size_t at) {
    throw annevo::UserError("a link with a subgraph endpoint ('{a b} -> c' or 'a -> {b c}') is not allowed in "
                            "annevo networks: write one edge statement per link",
                            file, lineAt(text, at));
  };
  std::size_t i = 0;
  while (i < n) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    if (c == '\n') {
      lineStart = true;
      ++i;
      continue;
    }
    if (std::isspace(c)) {
      ++i;
      continue;
    }
    if (c == '#' && lineStart) {  // preprocessor output line
      while (i < n && text[i] != '\n') ++i;
      continue;
    }
    lineStart = false;
    if (c == '/' && i + 1 < n && text[i + 1] == '/') {
      while (i < n && text[i] != '\n') ++i;
      continue;
    }
    if (c == '/' && i + 1 < n && text[i + 1] == '*') {
      const std::size_t end = text.find("*/", i + 2);
      if (end == std::string_view::npos) return;
      i = end + 2;
      continue;
    }
    if ((c == '-' && i + 1 < n && (text[i + 1] == '>' || text[i + 1] == '-'))) {
      if (lastWasCloseBrace) fail(i);
      afterEdgeOp = true;
      opAt = i;
      lastWasCloseBrace = false;
      i += 2;
      continue;
    }
    // Any other token: check it against a pending edge operator.
    if (c == '{' && afterEdgeOp) fail(opAt);
    if (c == '"') {
      ++i;
      while (i < n && text[i] != '"') i += (text[i] == '\\' && i + 1 < n) ? 2 : 1;
      ++i;
    } else if (c == '<') {
      int depth = 0;
      while (i < n) {
        if (text[i] == '<') ++depth;
        if (text[i] == '>' && --depth == 0) break;
        ++i;
      }
      ++i;
    } else if (idChar(c) || c == '-') {
      const std::size_t start = i;
      ++i;
      while (i < n && idChar(static_cast<unsigned char>(text[i]))) ++i;
      std::string word(text.substr(start, i - start));
      std::transform(word.begin(), word.end(), word.begin(), [](unsigned char ch) { return std::tolower(ch); });
      if (afterEdgeOp && word == "subgraph") fail(opAt);
    } else {
      ++i;
    }
    lastWasCloseBrace = c == '}';
    afterEdgeOp = false;
  }
}

// A memory channel for agread: hands the text to cgraph's scanner line by
// line, as agmemread does, but stays alive across agread calls so a second
// graph after the first one is found.
struct MemoryChannel {
  std::string_view text;
  std::size_t position = 0;
};

int readChannel(void* chan, char* buf, int bufsize) {
  auto* channel = static_cast<MemoryChannel*>(chan);
  if (bufsize <= 0 || channel->position >= channel->text.size()) return 0;
  std::size_t n = 0;
  const std::size_t room = static_cast<std::size_t>(bufsize);
  while (n < room && channel->position < channel->text.size()) {
    const char c = channel->text[channel->position++];
    buf[n++] = c;
    if (c == '\n') break;
  }
  return static_cast<int>(n);
}

// Step 2: parse under the lock and copy everything into a RawGraph.
RawGraph parseGraph(std::string_view text, const std::string& file) {
  std::lock_guard<std::recursive_mutex> lock(graphvizMutex());
  MessageCapture capture;
  static Agiodisc_t io{readChannel, AgIoDisc.putstr, AgIoDisc.flush};
  static Agdisc_t disc{&AgMemDisc, &AgIdDisc, &io};
  MemoryChannel channel{text, 0};
  agsetfile(cstr(kInputTag));  // also restarts cgraph's line counter
  GraphPtr g(agread(&channel, &disc));
  // Whatever follows the first graph: more graphs, or junk (a syntax error).
  int extraGraphs = 0;
  while (Agraph_t* extra = agread(&channel, &disc)) {
    agclose(extra);
    ++extraGraphs;
  }
  // A syntax error can leave the scanner inside a string, comment or HTML
  // label; the next read must start from a clean scanner.
  aaglex_destroy();
  if (!capture.messages.empty()) throwGraphvizMessage(capture.messages, file);
  if (!g) throw annevo::UserError("no graph found (expected 'digraph { ... }', see docs/dot-format.md)", file);
  if (extraGraphs > 0)
    throw annevo::UserError("more than one graph in the file (an annevo network file holds exactly one digraph)",
                            file);
  if (!agisdirected(g.get()))
    throw annevo::UserError("undirected graph: links are directed, write 'digraph' and '->'", file);
  if (agisstrict(g.get()))
    throw annevo::UserError("strict digraph: Graphviz silently merges repeated edges in strict graphs; write plain "
                            "'digraph'",
                            file);

  RawGraph raw;
  Agraph_t* root = g.get();
  raw.format = valueOf(root, agattr(root, AGRAPH, cstr("annevo_format"), nullptr));
  raw.incount = valueOf(root, agattr(root, AGRAPH, cstr("incount"), nullptr));
  raw.outcount = valueOf(root, agattr(root, AGRAPH, cstr("outcount"), nullptr));
  Agsym_t* typeSym = agattr(root, AGNODE, cstr("type"), nullptr);
  Agsym_t* activationSym = agattr(root, AGNODE, cstr("activation"), nullptr);
  Agsym_t* thetaSym = agattr(root, AGNODE, cstr("theta"), nullptr);
  Agsym_t* nodeOrderSym = agattr(root, AGNODE, cstr("order"), nullptr);
  Agsym_t* nameSym = agattr(root, AGNODE, cstr("name"), nullptr);
  Agsym_t* wSym = agattr(root, AGEDGE, cstr("w"), nullptr);
  Agsym_t* orderSym = agattr(root, AGEDGE, cstr("order"), nullptr);
  Agsym_t* layoutSym = agattr(root, AGEDGE, cstr("annevo_layout"), nullptr);
  raw.nodes.reserve(static_cast<std::size_t>(agnnodes(root)));
  for (Agnode_t* node = agfstnode(root); node != nullptr; node = agnxtnode(root, node)) {
    RawNode rn;
    rn.name = agnameof(node);
    rn.type = valueOf(node, typeSym);
    rn.activation = valueOf(node, activationSym);
    rn.theta = valueOf(node, thetaSym);
    rn.order = valueOf(node, nodeOrderSym);
    rn.neuronName = valueOf(node, nameSym);
    rn.hasLinks = agfstedge(root, node) != nullptr;
    raw.nodes.push_back(std::move(rn));
    for (Agedge_t* e = agfstout(root, node); e != nullptr; e = agnxtout(root, e)) {
      RawEdge re;
      re.tail = agnameof(agtail(e));
      re.head = agnameof(aghead(e));
      re.w = valueOf(e, wSym);
      re.order = valueOf(e, orderSym);
      re.layout = valueOf(e, layoutSym);
      re.sequence = AGSEQ(e);
      raw.edges.push_back(std::move(re));
    }
  }
  std::sort(raw.edges.begin(), raw.edges.end(),
            [](const RawEdge& a, const RawEdge& b) { return a.sequence < b.sequence; });
  return raw;
}

std::optional<long long> parseCount(const std::string& text, long long max) {
  long long value = 0;
  const char* first = text.data();
  const char* last = first + text.size();
  auto [ptr, ec] = std::from_chars(first, last, value);
  if (ec != std::errc() || ptr != last || value < 0 || value > max) return std::nullopt;
  return value;
}

// Why `text` is not a finite double, for messages.
std::string numberProblem(const std::string& text) {
  std::string lower = text;
  std::transform(lower.begin(), lower.end(), lower.begin(), [](unsigned char ch) { return std::tolower(ch); });
  if (lower.find("nan") != std::string::npos || lower.find("inf") != std::string::npos)
    return "is not finite (NaN and infinities are not allowed)";
  return "is not a number (expected a decimal like -0.25 or 1e-05, or a hex float like 0x1.8p-1)";
}

constexpr const char* kActivationChoices = "binary, linear, sigmoid or tanh";

// Step 3: validate and build; the names go to `names` when given.
RTNN buildNetwork(const RawGraph& raw, const std::string& file, NeuronNames* names) {
  using annevo::UserError;
  if (!raw.format)
    throw UserError("not an annevo network: graph attribute annevo_format is missing (expected annevo_format=" +
                        std::to_string(kDotFormatVersion) + ", see docs/dot-format.md)",
                    file);
  if (*raw.format != std::to_string(kDotFormatVersion))
    throw UserError("unsupported annevo_format '" + printable(*raw.format) + "' (this version reads format " +
                        std::to_string(kDotFormatVersion) + ")",
                    file);
  auto count = [&](const std::optional<std::string>& v, const char* what, const char* meaning) {
    if (!v) throw UserError(std::string("graph attribute ") + what + " is missing (expected " + meaning + ")", file);
    auto c = parseCount(*v, INT_MAX / 2);
    if (!c)
      throw UserError(std::string("graph attribute ") + what + "='" + printable(*v) +
                          "' is not a non-negative integer (expected " + meaning + ")",
                      file);
    return static_cast<std::size_t>(*c);
  };
  const std::size_t incount = count(raw.incount, "incount", "the number of input neurons");
  const std::size_t outcount = count(raw.outcount, "outcount", "the number of output neurons");

  // Neurons: ids, types, activations, thresholds.
  struct Parsed {
    int id;
    NeuronType type;
    Activation activation;
    double theta;
    std::size_t position;  // hidden neurons: position among them
  };
  std::vector<Parsed> neurons;
  neurons.reserve(raw.nodes.size());
  std::unordered_map<std::string, std::size_t> byName;  // node name -> index in neurons
  std::unordered_map<int, std::string> nameOfId;
  std::size_t inputsSeen = 0, outputsSeen = 0, hiddenSeen = 0;
  std::vector<const RawNode*> hiddenRaw;
  for (const RawNode& rn : raw.nodes) {
    const std::string who = "neuron '" + printable(rn.name) + "'";
    if (!rn.type) {
      if (rn.hasLinks)
        throw UserError("a link names " + who + ", which is not declared (no node statement with a type)", file);
      throw UserError(who + " has no type (expected type=input, output or hidden)", file);
    }
    auto id = parseCount(rn.name, INT_MAX - 1);
    if (!id) throw UserError(who + ": node names are neuron ids and must be non-negative integers", file);
    const int nid = static_cast<int>(*id);
    if (auto [it, fresh] = nameOfId.emplace(nid, rn.name); !fresh)
      throw UserError("neuron id " + std::to_string(nid) + " appears twice ('" + printable(it->second) + "' and '" +
                          printable(rn.name) + "')",
                      file);
    auto type = parseNeuronType(*rn.type);
    if (!type)
      throw UserError(who + ": unknown type '" + printable(*rn.type) + "' (expected input, output or hidden)", file);
    Activation activation = Activation::Linear;  // inputs: unused, linear by default
    if (rn.activation) {
      auto a = parseActivation(*rn.activation);
      if (!a)
        throw UserError(who + ": unknown activation '" + printable(*rn.activation) + "' (expected " +
                            kActivationChoices + ")",
                        file);
      activation = *a;
    } else if (*type != NeuronType::Input) {
      throw UserError(who + " (" + *rn.type + ") has no activation (expected activation=" + kActivationChoices + ")",
                      file);
    }
    double theta = 0.0;
    if (rn.theta) {
      auto t = parseFinite(*rn.theta);
      if (!t) throw UserError(who + ": theta '" + printable(*rn.theta) + "' " + numberProblem(*rn.theta), file);
      theta = *t;
    }
    if (*type == NeuronType::Input) ++inputsSeen;
    if (*type == NeuronType::Output) ++outputsSeen;
    if (*type == NeuronType::Hidden) hiddenRaw.push_back(&rn);
    byName.emplace(rn.name, neurons.size());
    neurons.push_back(Parsed{nid, *type, activation, theta, *type == NeuronType::Hidden ? hiddenSeen++ : 0});
  }
  // Hidden order: from the order attributes when given (all or none), else
  // the file's.
  {
    std::size_t withOrder = 0;
    std::vector<char> taken(hiddenSeen, 0);
    for (Parsed& p : neurons) {
      if (p.type != NeuronType::Hidden) continue;
      const RawNode& rn = *hiddenRaw[p.position];
      if (!rn.order) continue;
      ++withOrder;
      const std::string who = "hidden neuron " + std::to_string(p.id);
      auto o = parseCount(*rn.order, INT_MAX);
      if (!o || static_cast<std::size_t>(*o) >= hiddenSeen)
        throw UserError(who + ": order '" + printable(*rn.order) + "' is not an integer in 0.." +
                            std::to_string(hiddenSeen - 1) + " (the neuron's position among the hidden neurons)",
                        file);
      if (taken[static_cast<std::size_t>(*o)])
        throw UserError(who + ": another hidden neuron has order " + std::to_string(*o), file);
      taken[static_cast<std::size_t>(*o)] = 1;
      p.position = static_cast<std::size_t>(*o);
    }
    if (withOrder != 0 && withOrder != hiddenSeen)
      throw UserError("only " + std::to_string(withOrder) + " of " + std::to_string(hiddenSeen) +
                          " hidden neurons have an order attribute (give every hidden neuron an order, or none)",
                      file);
  }
  if (inputsSeen != incount)
    throw UserError("incount=" + std::to_string(incount) + " but the file has " + std::to_string(inputsSeen) +
                        " input neurons",
                    file);
  if (outputsSeen != outcount)
    throw UserError("outcount=" + std::to_string(outcount) + " but the file has " + std::to_string(outputsSeen) +
                        " output neurons",
                    file);
  // Ids: inputs 0..in-1, outputs in..in+out-1 (the RTNN's fixed numbering).
  const long long firstOutput = static_cast<long long>(incount);
  const long long firstHidden = firstOutput + static_cast<long long>(outcount);
  for (const Parsed& p : neurons) {
    const std::string who = toString(p.type).data() + std::string(" neuron ") + std::to_string(p.id);
    switch (p.type) {
      case NeuronType::Input:
        if (p.id >= firstOutput)
          throw UserError(who + ": input ids must be 0.." + std::to_string(firstOutput - 1), file);
        break;
      case NeuronType::Output:
        if (p.id < firstOutput || p.id >= firstHidden)
          throw UserError(who + ": output ids must be " + std::to_string(firstOutput) + ".." +
                              std::to_string(firstHidden - 1) + " (after the " + std::to_string(incount) +
                              " inputs)",
                          file);
        break;
      case NeuronType::Hidden:
        if (p.id < firstHidden)
          throw UserError(who + ": ids 0.." + std::to_string(firstHidden - 1) +
                              " belong to the input and output neurons",
                          file);
        break;
    }
  }

  // Names: inputs and outputs only, each valid and used once.
  NeuronNames parsedNames;
  {
    std::unordered_map<std::string, int> owner;  // name -> neuron id
    for (const RawNode& rn : raw.nodes) {
      if (!rn.neuronName) continue;
      const Parsed& p = neurons[byName.at(rn.name)];
      const std::string who = toString(p.type).data() + std::string(" neuron ") + std::to_string(p.id);
      if (p.type == NeuronType::Hidden)
        throw UserError(who + ": name='" + printable(*rn.neuronName) +
                            "' (names are for inputs and outputs: the sensor or actuator a neuron stands for)",
                        file);
      if (auto problem = neuronNameProblem(*rn.neuronName))
        throw UserError(who + ": name '" + printable(*rn.neuronName) + "' " + *problem, file);
      if (auto [it, fresh] = owner.emplace(*rn.neuronName, p.id); !fresh)
        throw UserError(who + ": name '" + *rn.neuronName + "' is also the name of neuron " +
                            std::to_string(it->second) + " (expected each name once)",
                        file);
      std::vector<std::string>& list = p.type == NeuronType::Input ? parsedNames.inputs : parsedNames.outputs;
      list.resize(p.type == NeuronType::Input ? incount : outcount);
      list[static_cast<std::size_t>(p.id) - (p.type == NeuronType::Input ? 0 : incount)] = *rn.neuronName;
    }
  }

  // Links: endpoints, weights, R1-R3, order. Layout edges (annevo_layout)
  // only order the pictures: they must join two inputs or two outputs.
  struct ParsedLink {
    int from, to;
    double w;
    std::size_t position;
  };
  std::vector<const RawEdge*> linkEdges;
  for (const RawEdge& re : raw.edges) {
    if (!re.layout) {
      linkEdges.push_back(&re);
      continue;
    }
    const Parsed& from = neurons[byName.at(re.tail)];
    const Parsed& to = neurons[byName.at(re.head)];
    const std::string what = "layout edge " + std::to_string(from.id) + " -> " + std::to_string(to.id);
    if (*re.layout != "order")
      throw UserError(what + ": annevo_layout='" + printable(*re.layout) + "' (expected \"order\")", file);
    if (from.type != to.type || from.type == NeuronType::Hidden)
      throw UserError(what + " must join two inputs or two outputs (it orders them in pictures)", file);
    if (re.w) throw UserError(what + " has a weight w (a layout edge is not a link; drop w or annevo_layout)", file);
  }
  std::vector<ParsedLink> links;
  links.reserve(linkEdges.size());
  std::size_t withOrder = 0;
  std::vector<char> orderTaken(linkEdges.size(), 0);
  std::unordered_map<std::uint64_t, std::size_t> seenPairs;
  for (std::size_t k = 0; k < linkEdges.size(); ++k) {
    const RawEdge& re = *linkEdges[k];
    const Parsed& from = neurons[byName.at(re.tail)];
    const Parsed& to = neurons[byName.at(re.head)];
    const std::string what = "link " + std::to_string(from.id) + " -> " + std::to_string(to.id);
    if (to.type == NeuronType::Input)
      throw UserError(what + " ends at input neuron " + std::to_string(to.id) + " (inputs have no incoming links)",
                      file);
    if (from.type == NeuronType::Output)
      throw UserError(what + " starts at output neuron " + std::to_string(from.id) +
                          " (outputs have no outgoing links)",
                      file);
    const std::uint64_t pair =
        (static_cast<std::uint64_t>(static_cast<std::uint32_t>(from.id)) << 32) | static_cast<std::uint32_t>(to.id);
    if (!seenPairs.emplace(pair, k).second)
      throw UserError(what + " appears twice (at most one link per pair of neurons)", file);
    if (!re.w) throw UserError(what + " has no weight (expected w=\"<number>\")", file);
    auto w = parseFinite(*re.w);
    if (!w) throw UserError(what + ": weight w '" + printable(*re.w) + "' " + numberProblem(*re.w), file);
    std::size_t position = k;
    if (re.order) {
      ++withOrder;
      auto o = parseCount(*re.order, INT_MAX);
      if (!o || static_cast<std::size_t>(*o) >= linkEdges.size())
        throw UserError(what + ": order '" + printable(*re.order) + "' is not an integer in 0.." +
                            std::to_string(linkEdges.size() - 1) + " (the link's position)",
                        file);
      position = static_cast<std::size_t>(*o);
      if (orderTaken[position]) throw UserError(what + ": another link has order " + std::to_string(position), file);
      orderTaken[position] = 1;
    }
    links.push_back(ParsedLink{from.id, to.id, *w, position});
  }
  if (withOrder != 0 && withOrder != links.size())
    throw UserError("only " + std::to_string(withOrder) + " of " + std::to_string(links.size()) +
                        " links have an order attribute (give every link an order, or none)",
                    file);
  std::sort(links.begin(), links.end(),
            [](const ParsedLink& a, const ParsedLink& b) { return a.position < b.position; });

  // Build: inputs and outputs by id, hidden neurons and links in order.
  RTNN net(incount, outcount);
  std::vector<const Parsed*> hidden(hiddenSeen, nullptr);
  for (const Parsed& p : neurons) {
    if (p.type == NeuronType::Hidden) {
      hidden[p.position] = &p;
    } else {
      net.setActivation(p.id, p.activation);
      net.setTheta(p.id, p.theta);
    }
  }
  for (const Parsed* p : hidden) net.addHiddenNeuron(p->activation, p->theta, p->id);
  for (const ParsedLink& l : links) net.addLink(l.from, l.to, l.w);
  if (names) *names = std::move(parsedNames);
  return net;
}

constexpr std::size_t kMaxFileBytes = std::size_t{256} << 20;

}  // namespace

// --- numbers ---------------------------------------------------------------------

std::string formatExact(double value) {
  char buf[64];
  auto [ptr, ec] = std::to_chars(buf, buf + sizeof buf, value);
  if (ec != std::errc()) throw std::logic_error("to_chars failed");
  return std::string(buf, ptr);
}

std::optional<double> parseFinite(std::string_view text) {
  std::string_view rest = text;
  bool negative = false;
  if (!rest.empty() && (rest.front() == '+' || rest.front() == '-')) {
    negative = rest.front() == '-';
    rest.remove_prefix(1);
  }
  if (rest.empty() || rest.front() == '+' || rest.front() == '-') return std::nullopt;
  std::chars_format format = std::chars_format::general;
  if (rest.size() > 2 && rest[0] == '0' && (rest[1] == 'x' || rest[1] == 'X')) {
    format = std::chars_format::hex;
    rest.remove_prefix(2);
  }
  double value = 0.0;
  auto [ptr, ec] = std::from_chars(rest.data(), rest.data() + rest.size(), value, format);
  if (ec != std::errc() || ptr != rest.data() + rest.size() || !std::isfinite(value)) return std::nullopt;
  return negative ? -value : value;
}

// --- atomic files ------------------------------------------------------------------

namespace {

// One file written in full to a temporary file beside `path` (flushed, mode
// 0644), not yet renamed. Returns the temporary file's name.
std::string writeTemporary(const std::string& path, std::string_view bytes) {
  using annevo::UserError;
  if (path.empty()) throw UserError("empty output file name");
  std::string temp = path + ".tmp.XXXXXX";
  const int fd = ::mkstemp(temp.data());
  if (fd < 0) throw UserError(std::string("cannot create a temporary file beside it: ") + std::strerror(errno), path);
  auto fail = [&](const char* what) {
    const int err = errno;
    ::close(fd);
    ::unlink(temp.c_str());
    throw UserError(std::string(what) + ": " + std::strerror(err), path);
  };
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      fail("cannot write");
    }
    done += static_cast<std::size_t>(n);
  }
  if (::fchmod(fd, 0644) != 0) fail("cannot set permissions");
  if (::fsync(fd) != 0) fail("cannot flush");
  if (::close(fd) != 0) {
    const int err = errno;
    ::unlink(temp.c_str());
    throw UserError(std::string("cannot write: ") + std::strerror(err), path);
  }
  return temp;
}

}  // namespace

void writeFileAtomically(const std::string& path, std::string_view bytes) {
  const std::pair<std::string, std::string_view> file{path, bytes};
  writeFilesAtomically(std::span(&file, 1));
}

void writeFilesAtomically(std::span<const std::pair<std::string, std::string_view>> files) {
  std::vector<std::string> temps;
  auto removeTemps = [&temps](std::size_t from) {
    for (std::size_t i = from; i < temps.size(); ++i) ::unlink(temps[i].c_str());
  };
  try {
    for (const auto& [path, bytes] : files) temps.push_back(writeTemporary(path, bytes));
  } catch (...) {
    removeTemps(0);
    throw;
  }
  for (std::size_t i = 0; i < files.size(); ++i) {
    if (::rename(temps[i].c_str(), files[i].first.c_str()) != 0) {
      const int err = errno;
      removeTemps(i);
      throw annevo::UserError(std::string("cannot replace the file: ") + std::strerror(err), files[i].first);
    }
  }
}

// --- NNOutput ----------------------------------------------------------------------

void GraphDeleter::operator()(Agraph_s* graph) const {
  if (graph == nullptr) return;
  std::lock_guard<std::recursive_mutex> lock(graphvizMutex());
  agclose(graph);
}

std::optional<std::string> neuronNameProblem(std::string_view name) {
  if (name.empty()) return "is empty";
  if (name.size() > 64) return "is longer than 64 bytes";
  for (unsigned char c : name) {
    if (c < 0x20 || c == 0x7f) return "holds a control character";
    if (c == '"' || c == '\\') return "holds a '\"' or '\\' (not allowed in names)";
  }
  return std::nullopt;
}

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

// --- NNInput -------------------------------------------------------------------------

RTNN NNInput::readFromString(std::string_view text, const std::string& name, NeuronNames* names) {
  using annevo::UserError;
  if (text.size() > kMaxFileBytes)
    throw UserError("file too large (" + std::to_string(text.size()) + " bytes; at most " +
                        std::to_string(kMaxFileBytes) + ")",
                    name);
  if (text.find_first_not_of(" \t\r\n\f\v") == std::string_view::npos)
    throw UserError("empty file (expected a Graphviz digraph, see docs/dot-format.md)", name);
  if (auto nul = text.find('\0'); nul != std::string_view::npos)
    throw UserError("binary data (a NUL byte; expected a Graphviz .dot text file)", name, lineAt(text, nul));
  rejectSubgraphEndpoints(text, name);
  const RawGraph raw = parseGraph(text, name);
  return buildNetwork(raw, name, names);
}

RTNN NNInput::readFromFile(const std::string& path, NeuronNames* names) {
  using annevo::UserError;
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (f == nullptr) throw UserError(std::string("cannot open: ") + std::strerror(errno), path);
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> file(f, &std::fclose);
  std::string text;
  char buf[65536];
  while (true) {
    const std::size_t n = std::fread(buf, 1, sizeof buf, f);
    text.append(buf, n);
    if (text.size() > kMaxFileBytes)
      throw UserError("file too large (more than " + std::to_string(kMaxFileBytes) + " bytes)", path);
    if (n < sizeof buf) break;
  }
  if (std::ferror(f)) throw UserError(std::string("cannot read: ") + std::strerror(errno), path);
  return readFromString(text, path, names);
}

}  // namespace ann
