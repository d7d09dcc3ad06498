// NNInput: Graphviz -> RTNN (thesis 5.3.1; schema in docs/dot-format.md).
//
//  1. Reject what cgraph cannot be trusted with: empty text, NUL bytes, edges
//     with a subgraph endpoint ("{a b} -> {c d}" creates |a|*|b| edges from a
//     few bytes, a memory bomb).
//  2. Parse with agread, capturing Graphviz's messages through agseterrf;
//     any message (error or warning) rejects the file with its line. Text
//     after the first graph is parsed too, so a second graph is reported, and
//     the scanner is reset so the next read starts clean.
//     Then, from the text: a neuron declared twice, an edge end without a
//     node statement of its own (checkStatements; lines starting with '#'
//     were refused in step 1, so Graphviz's line numbers stay the file's).
//  3. Copy names and attributes into plain structs, close the graph, then
//     validate everything (types, counts, ids, activations, numbers, links
//     R1-R3, neuron and link order) and build the RTNN in that order.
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
#include <mutex>
#include <stdexcept>
#include <unordered_map>
#include <utility>
#include <vector>

#include "annevo/error.h"
#include "ann/nn_io.h"
#include "dot_common.h"

// cgraph's flex scanner (prefix "aag"): yylex_destroy frees the scanner's
// buffers and resets its globals, including the start condition. Exported by
// libcgraph but not declared in its headers.
extern "C" int aaglex_destroy(void);

namespace ann {

using dot::cstr;
using dot::graphvizMutex;
using dot::MessageCapture;
using dot::printable;

namespace {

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
    if (c == '#' && lineStart)  // a C preprocessor line marker ("# 12 \"x.dot\"") would renumber lines
      throw annevo::UserError(
          "a line starting with '#': Graphviz reads it as a C preprocessor line marker, which changes the file "
          "name and line numbers in its messages; expected no such lines (use // or /* */ comments)",
          file, lineAt(text, i));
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

// Step 2b, on text cgraph parsed without error: what cgraph merges or
// accepts silently, found in the text itself (cgraph keeps no line numbers
// for nodes). A neuron declared by two node statements is an error naming
// both lines; an edge end without a node statement of its own is an error
// even when a `node [type=...]` default would make it a neuron.
struct DotToken {
  enum class Kind { Id, EdgeOp, Punct } kind;
  std::string text;  // an id without its quotes, or the punctuation character
  int line;
  bool quoted = false;
};

std::vector<DotToken> dotTokens(std::string_view text) {
  std::vector<DotToken> out;
  const std::size_t n = text.size();
  int line = 1;
  std::size_t i = 0;
  while (i < n) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    if (c == '\n') {
      ++line;
      ++i;
    } else if (std::isspace(c)) {
      ++i;
    } else if (c == '/' && i + 1 < n && text[i + 1] == '/') {
      while (i < n && text[i] != '\n') ++i;
    } else if (c == '/' && i + 1 < n && text[i + 1] == '*') {
      const std::size_t end = std::min(text.find("*/", i + 2), n);
      line += static_cast<int>(std::count(text.begin() + static_cast<std::ptrdiff_t>(i),
                                          text.begin() + static_cast<std::ptrdiff_t>(end), '\n'));
      i = std::min(end + 2, n);
    } else if (c == '"') {
      DotToken t{DotToken::Kind::Id, {}, line, true};
      for (++i; i < n && text[i] != '"'; ++i) {
        if (text[i] == '\\' && i + 1 < n && (text[i + 1] == '"' || text[i + 1] == '\n')) {
          if (text[++i] == '"')
            t.text += '"';
          else
            ++line;  // a continued line
          continue;
        }
        if (text[i] == '\n') ++line;
        t.text += text[i];
      }
      ++i;
      out.push_back(std::move(t));
    } else if (c == '<') {
      DotToken t{DotToken::Kind::Id, {}, line, true};
      for (int depth = 0; i < n; ++i) {
        if (text[i] == '\n') ++line;
        if (text[i] == '<') ++depth;
        if (text[i] == '>' && --depth == 0) break;
        t.text += text[i];
      }
      ++i;
      out.push_back(std::move(t));
    } else if (c == '-' && i + 1 < n && (text[i + 1] == '>' || text[i + 1] == '-')) {
      out.push_back({DotToken::Kind::EdgeOp, "->", line});
      i += 2;
    } else if (idChar(c) || c == '-') {
      const std::size_t start = i++;
      while (i < n && idChar(static_cast<unsigned char>(text[i]))) ++i;
      out.push_back({DotToken::Kind::Id, std::string(text.substr(start, i - start)), line});
    } else {
      out.push_back({DotToken::Kind::Punct, std::string(1, static_cast<char>(c)), line});
      ++i;
    }
  }
  return out;
}

void checkStatements(std::string_view text, const std::string& file) {
  const std::vector<DotToken> t = dotTokens(text);
  auto punct = [&](std::size_t k, char c) {
    return k < t.size() && t[k].kind == DotToken::Kind::Punct && t[k].text[0] == c;
  };
  auto id = [&](std::size_t k) { return k < t.size() && t[k].kind == DotToken::Kind::Id; };
  auto keyword = [&](std::size_t k, std::string_view word) {
    if (!id(k) || t[k].quoted || t[k].text.size() != word.size()) return false;
    for (std::size_t j = 0; j < word.size(); ++j)
      if (std::tolower(static_cast<unsigned char>(t[k].text[j])) != word[j]) return false;
    return true;
  };
  auto skipAttributes = [&](std::size_t k) {
    while (punct(k, '[')) {
      while (k < t.size() && !punct(k, ']')) ++k;
      ++k;
    }
    return k;
  };
  auto skipPort = [&](std::size_t k) {
    while (punct(k, ':') && id(k + 1)) k += 2;
    return k;
  };
  struct End {
    std::size_t token;
    std::string link;
  };
  std::unordered_map<std::string, int> declared;  // neuron name -> line of its node statement
  std::vector<End> ends;
  std::size_t i = 0;
  while (i < t.size() && !punct(i, '{')) ++i;  // [strict] digraph [NAME]
  while (i < t.size()) {
    if (keyword(i, "subgraph")) {
      i += id(i + 1) && !punct(i + 1, '{') ? 2 : 1;
    } else if (keyword(i, "graph") || keyword(i, "node") || keyword(i, "edge")) {
      i = skipAttributes(i + 1);
    } else if (id(i) && punct(i + 1, '=')) {
      i += 3;  // NAME = VALUE
    } else if (id(i)) {
      std::size_t k = skipPort(i + 1);
      if (k < t.size() && t[k].kind == DotToken::Kind::EdgeOp) {
        std::vector<std::size_t> chain{i};
        while (k < t.size() && t[k].kind == DotToken::Kind::EdgeOp && id(k + 1)) {
          chain.push_back(k + 1);
          k = skipPort(k + 2);
        }
        for (std::size_t j = 0; j + 1 < chain.size(); ++j) {
          const std::string link = "link " + printable(t[chain[j]].text) + " -> " + printable(t[chain[j + 1]].text);
          ends.push_back({chain[j], link});
          ends.push_back({chain[j + 1], link});
        }
      } else if (auto [it, fresh] = declared.emplace(t[i].text, t[i].line); !fresh) {
        throw annevo::UserError("neuron '" + printable(t[i].text) + "' is declared twice (lines " +
                                    std::to_string(it->second) + " and " + std::to_string(t[i].line) +
                                    "); expected one node statement per neuron",
                                file, t[i].line);
      }
      i = skipAttributes(k);
    } else {
      ++i;
    }
  }
  for (const End& e : ends)
    if (!declared.count(t[e.token].text))
      throw annevo::UserError(e.link + ": neuron '" + printable(t[e.token].text) +
                                  "' is not declared (expected a node statement of its own; a node [type=...] "
                                  "default declares no neuron)",
                              file, t[e.token].line);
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
  // A number beyond a double: too small (it would be read as 0) or too large.
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (!text.empty() && end == text.c_str() + text.size() && errno == ERANGE) {
    if (std::abs(v) < 1.0)
      return "underflows: it is too small for a double and would be read as 0 (the smallest is about 4.9e-324; "
             "write 0 for zero)";
    return "is too large for a double (at most about 1.8e308)";
  }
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
    if (!id && !rn.name.empty() &&
        std::all_of(rn.name.begin(), rn.name.end(), [](unsigned char ch) { return std::isdigit(ch); }))
      throw UserError(who + ": neuron id " + printable(rn.name) + " is too large (ids go up to " +
                          std::to_string(INT_MAX - 1) + ", so that the next id, one above the largest, fits an int)",
                      file);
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

constexpr std::size_t kMaxFileBytes = annevo::kMaxInputBytes;

}  // namespace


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
  if (raw.format) checkStatements(text, name);  // (without, buildNetwork says it is no annevo network)
  return buildNetwork(raw, name, names);
}

RTNN NNInput::readFromFile(const std::string& path, NeuronNames* names) {
  // A regular file of at most kMaxFileBytes (docs/files.md).
  return readFromString(annevo::readFile(path, "a Graphviz .dot network (docs/dot-format.md)", kMaxFileBytes), path,
                        names);
}

}  // namespace ann
