// ann::exportC: an RTNN as dependency-free C99 (include/ann/c_export.h;
// docs/real-robot.md).
//  1. Check the prefix; compile the network (the flat form of rtnn.h); for q16
//     round weights and thresholds to Q16.16 and check that no neuron's exact
//     64-bit sum can overflow.
//  2. Header: the number type, the counts, the state struct, the two functions.
//  3. Source: the constant tables (incoming-link offsets, sources, weights,
//     thresholds; for q16 the tanh table), the activation helpers the network
//     uses, reset and step. step follows stepKernel in src/ann/rtnn.cpp
//     statement for statement, one loop per activation run.
// Every emitted loop, variable and helper is emitted only when it is used, so
// the code compiles without a warning under -Wall -Wextra -pedantic.
#include "ann/c_export.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <system_error>
#include <utility>
#include <vector>

#include "ann/nn_io.h"
#include "annevo/error.h"
#include "annevo/files.h"

namespace ann {

std::string_view toString(CNumberType type) {
  switch (type) {
    case CNumberType::Double:
      return "double";
    case CNumberType::Float:
      return "float";
    case CNumberType::Q16:
      return "q16";
  }
  return "?";
}

std::optional<CNumberType> parseCNumberType(std::string_view name) {
  if (name == "double") return CNumberType::Double;
  if (name == "float") return CNumberType::Float;
  if (name == "q16") return CNumberType::Q16;
  return std::nullopt;
}

std::string checkCPrefix(std::string_view prefix) {
  if (prefix.empty()) return "the prefix is empty (expected a C identifier such as robot_net)";
  if (prefix.size() > kMaxCPrefixLength)
    return "the prefix has " + std::to_string(prefix.size()) + " characters (at most " +
           std::to_string(kMaxCPrefixLength) + ", so that every exported name stays within C99's 31)";
  if (prefix[0] == '_') return "the prefix starts with '_' (such names are reserved in C)";
  if (std::isdigit(static_cast<unsigned char>(prefix[0])))
    return "the prefix starts with a digit (expected a C identifier: a letter, then letters, digits or '_')";
  for (char ch : prefix) {
    const auto u = static_cast<unsigned char>(ch);
    if (!(std::isalnum(u) || ch == '_') || u >= 0x80)
      return "the prefix contains '" + std::string(1, ch) +
             "' (expected a C identifier: a letter, then letters, digits or '_')";
  }
  return {};
}

namespace {

constexpr std::int64_t kQ16One = 65536;
// q16 overflow bound: |acc| <= sum|w_raw| * 2^31 plus |theta_raw| * 2^16 plus
// the rounding half must stay below 2^63 (see the header comment).
constexpr std::uint64_t kQ16MaxAbsWeightSum = (std::uint64_t{1} << 32) - (std::uint64_t{1} << 17);
// tanh table: kTanhSegments cubic segments of width 1/8 on [0, 8).
constexpr int kTanhSegments = 64;

std::string hexDouble(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%a", v);
  return buf;
}

// Weight or threshold as a literal of the number type.
std::string realLiteral(double v, CNumberType type) {
  switch (type) {
    case CNumberType::Double:
      return hexDouble(v);
    case CNumberType::Float:
      return hexDouble(static_cast<double>(static_cast<float>(v))) + "f";
    case CNumberType::Q16:
      return std::to_string(std::llround(v * static_cast<double>(kQ16One)));
  }
  return {};
}

// The smallest unsigned type holding every value up to `max`.
const char* indexType(std::size_t max) {
  if (max <= 0xFF) return "uint8_t";
  if (max <= 0xFFFF) return "uint16_t";
  return "uint32_t";
}

// "static const T NAME[n] = { ... };" with `perLine` items per line.
void appendTable(std::string& out, const std::string& type, const std::string& name,
                 const std::vector<std::string>& items, std::size_t perLine, const std::string& comment) {
  out += "/* " + comment + " */\n";
  out += "static const " + type + " " + name + "[" + std::to_string(items.size()) + "] = {";
  for (std::size_t i = 0; i < items.size(); ++i) {
    out += i % perLine == 0 ? "\n    " : " ";
    out += items[i];
    if (i + 1 < items.size()) out += ",";
  }
  out += "\n};\n\n";
}

// The index expression "j - base" (or "j" for base 0).
std::string minus(const std::string& var, std::size_t base) {
  return base == 0 ? var : var + " - " + std::to_string(base);
}

// Cubic Hermite coefficients (a, b, c, d of a + b t + c t^2 + d t^3, t in
// [0, 1)) of tanh on segment i of width 1/8, in Q2.30.
std::vector<std::int64_t> tanhSegment(int i) {
  const double h = 0.125;
  const double y0 = std::tanh(i * h), y1 = std::tanh((i + 1) * h);
  const double d0 = h * (1.0 - y0 * y0), d1 = h * (1.0 - y1 * y1);
  const double coeff[4] = {y0, d0, 3.0 * (y1 - y0) - 2.0 * d0 - d1, 2.0 * (y0 - y1) + d0 + d1};
  std::vector<std::int64_t> q;
  for (double c : coeff) q.push_back(std::llround(std::ldexp(c, 30)));
  return q;
}

// Q16.16 value of a weight or threshold; UserError when out of range.
std::int64_t q16Raw(double v, const std::string& what, const std::string& netName) {
  const double scaled = v * static_cast<double>(kQ16One);
  if (!(std::fabs(scaled) <= 2147483647.0))
    throw annevo::UserError(
        what + " is " + formatExact(v) + ", outside the q16 range (|value| <= 32767.99998; use --type float or double)",
        netName);
  return std::llround(scaled);
}

struct Generator {
  const RTNN& rtnn;
  const CompiledNet net;  // compiled once from rtnn
  const CExportOptions& opt;
  std::string P;     // prefix
  std::string real;  // P_real
  bool q16, usesLibm = false;
  bool usesActivation[4] = {false, false, false, false};  // by Activation

  Generator(const RTNN& r, const CExportOptions& o)
      : rtnn(r), net(compile(r)), opt(o), P(o.prefix), real(o.prefix + "_real"), q16(o.type == CNumberType::Q16) {
    for (std::size_t j = net.inputs; j < net.neurons; ++j)
      if (!constant(j)) usesActivation[static_cast<int>(net.activation[j])] = true;
    usesLibm = !q16 && (usesActivation[static_cast<int>(Activation::Sigmoid)] ||
                        usesActivation[static_cast<int>(Activation::Tanh)]);
  }
  bool uses(Activation a) const { return usesActivation[static_cast<int>(a)]; }
  // Double only: a neuron without incoming links is a constant, phi(0 - theta).
  bool constant(std::size_t j) const { return opt.type == CNumberType::Double && net.offsets[j] == net.offsets[j + 1]; }
  // True if some non-input neuron is computed by a loop (not a constant).
  bool anyLoop() const {
    for (std::size_t j = net.inputs; j < net.neurons; ++j)
      if (!constant(j)) return true;
    return false;
  }
  std::size_t hidden() const { return net.neurons - net.inputs - net.outputs; }

  // 1. q16 range and overflow checks, with the neuron's or link's ids.
  void checkQ16(const std::string& netName) const {
    const auto& neurons = rtnn.neurons();
    for (std::size_t j = net.inputs; j < net.neurons; ++j) {
      const std::string id = std::to_string(neurons[j].id);
      q16Raw(net.theta[j], "the threshold of neuron " + id, netName);
      std::uint64_t sum = 0;
      for (std::uint32_t k = net.offsets[j]; k < net.offsets[j + 1]; ++k) {
        const std::string link = std::to_string(neurons[net.sources[k]].id) + "->" + id;
        sum += static_cast<std::uint64_t>(std::llabs(q16Raw(net.weights[k], "the weight of link " + link, netName)));
      }
      if (sum > kQ16MaxAbsWeightSum)
        throw annevo::UserError("the incoming weights of neuron " + id + " add up to |w| = " +
                                    formatExact(static_cast<double>(sum) / static_cast<double>(kQ16One)) +
                                    ", more than q16's exact 64-bit sums allow (65534; use --type float or double)",
                                netName);
    }
  }

  std::string summary() const {
    return std::to_string(net.inputs) + " inputs, " + std::to_string(net.outputs) + " outputs, " +
           std::to_string(hidden()) + " hidden neurons, " + std::to_string(net.links()) + " links; number type " +
           std::string(toString(opt.type)) + "; input timing " + toString(opt.timing);
  }

  // 2. PREFIX.h
  std::string header() const {
    std::string h;
    h += "/* " + P + ".h: a recurrent network (RTNN) exported by `annevo net export`.\n";
    h += " * " + summary() + ".\n";
    h += " * Generated code: re-export the network instead of editing it. API and number\n";
    h += " * types: the annevo documentation, docs/real-robot.md. */\n";
    h += "#ifndef " + P + "_H_INCLUDED\n#define " + P + "_H_INCLUDED\n\n";
    if (q16) h += "#include <stdint.h>\n\n";
    h += "#ifdef __cplusplus\nextern \"C\" {\n#endif\n\n";
    switch (opt.type) {
      case CNumberType::Double:
        h += "typedef double " + real + ";\n";
        break;
      case CNumberType::Float:
        h += "typedef float " + real + ";\n";
        break;
      case CNumberType::Q16:
        h += "/* Q16.16 fixed point: the value x is stored as x * 65536, rounded. */\n";
        h += "typedef int32_t " + real + ";\n";
        h += "#define " + P + "_FRACTION_BITS 16\n";
        h += "#define " + P + "_ONE ((" + real + ")65536) /* 1.0 */\n";
        break;
    }
    h += "#define " + P + "_INPUTS " + std::to_string(net.inputs) + "\n";
    h += "#define " + P + "_OUTPUTS " + std::to_string(net.outputs) + "\n";
    h += "#define " + P + "_NEURONS " + std::to_string(net.neurons) + "\n\n";
    h += "/* Every neuron's state: index 0.." + std::to_string(net.inputs) + "-1 inputs, then outputs, then hidden\n";
    h += " * neurons; the network file's neuron ids by index:";
    const auto& neurons = rtnn.neurons();
    for (std::size_t j = 0; j < neurons.size(); ++j) {
      h += j % 12 == 0 ? "\n *  " : " ";
      h += std::to_string(j) + ":" + std::to_string(neurons[j].id);
    }
    h += "\n * next is scratch for " + P + "_step. */\n";
    const std::string size = std::to_string(std::max<std::size_t>(net.neurons, 1));
    h += "typedef struct " + P + "_state {\n";
    h += "  " + real + " current[" + size + "];\n";
    h += "  " + real + " next[" + size + "];\n";
    h += "} " + P + "_state;\n\n";
    h += "/* Every state to 0. */\n";
    h += "void " + P + "_reset(" + P + "_state *s);\n";
    h += "/* One timestep: in holds " + P + "_INPUTS values (NULL keeps the input neurons'\n";
    h += " * states), out receives " + P + "_OUTPUTS values (NULL: not written). */\n";
    h += "void " + P + "_step(" + P + "_state *s, const " + real + " *in, " + real + " *out);\n\n";
    h += "#ifdef __cplusplus\n}\n#endif\n\n#endif\n";
    return h;
  }

  // 3a. Tables.
  void tables(std::string& c) const {
    const std::size_t in = net.inputs, n = net.neurons;
    if (!anyLoop()) return;
    const std::string elem = q16 ? "int32_t" : real;
    if (net.links() > 0) {
      std::vector<std::string> off, src, w;
      for (std::size_t j = in; j <= n; ++j) off.push_back(std::to_string(net.offsets[j]));
      for (std::size_t k = 0; k < net.links(); ++k) {
        src.push_back(std::to_string(net.sources[k]));
        w.push_back(realLiteral(net.weights[k], opt.type));
      }
      appendTable(c, indexType(net.links()), P + "_offsets", off, 16,
                  "incoming links of neuron j (j >= " + std::to_string(in) + "): [" + P + "_offsets[" + minus("j", in) +
                      "], " + P + "_offsets[" + minus("j", in) + " + 1])");
      appendTable(c, indexType(n == 0 ? 0 : n - 1), P + "_sources", src, 16,
                  "source neuron index of each link, in the network file's link order");
      appendTable(c, elem, P + "_weights", w, q16 ? 8 : 4, q16 ? "link weights, Q16.16" : "link weights");
    }
    std::vector<std::string> th;
    for (std::size_t j = in; j < n; ++j) th.push_back(realLiteral(net.theta[j], opt.type));
    appendTable(c, elem, P + "_theta", th, q16 ? 8 : 4,
                "threshold of neuron j at [" + minus("j", in) + "]" + (q16 ? ", Q16.16" : ""));
    if (q16 && (uses(Activation::Tanh) || uses(Activation::Sigmoid))) {
      c += "/* tanh on [0, 8): segment i covers [i/8, (i+1)/8); a + b t + c t^2 + d t^3 with t in [0, 1)\n";
      c += " * (cubic Hermite interpolation of tanh and its derivative at both ends), Q2.30. */\n";
      c += "static const int32_t " + P + "_tanh_table[" + std::to_string(kTanhSegments) + "][4] = {";
      for (int i = 0; i < kTanhSegments; ++i) {
        const auto q = tanhSegment(i);
        c += i % 2 == 0 ? "\n    " : " ";
        for (std::size_t a = 0; a < q.size(); ++a) {
          c += a == 0 ? "{" : ", ";
          c += std::to_string(q[a]);
        }
        c += "}";
        if (i + 1 < kTanhSegments) c += ",";
      }
      c += "\n};\n\n";
    }
  }

  // 3b. Activation helpers of the used activations.
  void helpers(std::string& c) const {
    if (!q16) {
      const bool f = opt.type == CNumberType::Float;
      const std::string one = f ? "1.0f" : "1.0", zero = f ? "0.0f" : "0.0";
      if (uses(Activation::Binary))
        c += "static " + real + " " + P + "_binary(" + real + " x) { return x > " + zero + " ? " + one + " : " + zero +
             "; }\n";
      if (uses(Activation::Sigmoid))
        c += "static " + real + " " + P + "_sigmoid(" + real + " x) { return " + one + " / (" + one + " + " +
             (f ? "expf" : "exp") + "(-x)); }\n";
      if (uses(Activation::Tanh))
        c += "static " + real + " " + P + "_tanh(" + real + " x) { return " + (f ? "tanhf" : "tanh") + "(x); }\n";
      if (uses(Activation::Binary) || uses(Activation::Sigmoid) || uses(Activation::Tanh)) c += "\n";
      return;
    }
    const bool curve = uses(Activation::Tanh) || uses(Activation::Sigmoid);
    if (!uses(Activation::Linear) && !curve && !uses(Activation::Binary)) return;
    c += "/* Activations take the exact sum of products minus the threshold in Q32.32\n";
    c += " * and return a Q16.16 state. */\n";
    if (uses(Activation::Linear) || curve) {
      c += "/* v / 2^k rounded to nearest, ties away from zero (no shift of a negative value). */\n";
      c += "static int64_t " + P + "_round_shift(int64_t v, unsigned k) {\n";
      c += "  const int64_t half = (int64_t)1 << (k - 1);\n";
      c += "  return v >= 0 ? (v + half) >> k : -((half - v) >> k);\n}\n";
    }
    if (uses(Activation::Linear)) {
      c += "static int32_t " + P + "_linear(int64_t x) {\n";
      c += "  const int64_t y = " + P + "_round_shift(x, 16);\n";
      c += "  return y > 2147483647 ? 2147483647 : y < -2147483647 ? -2147483647 : (int32_t)y; /* saturate */\n}\n";
    }
    if (uses(Activation::Binary)) c += "static int32_t " + P + "_binary(int64_t x) { return x > 0 ? 65536 : 0; }\n";
    if (curve) {
      c += "/* tanh(a) in Q2.30 for a Q32.32 magnitude a >= 0; 1 from a = 8 on (tanh(8) = 1 - 2.3e-7). */\n";
      c += "static int64_t " + P + "_tanh_q30(int64_t a) {\n";
      c += "  const int32_t *p;\n  int64_t t, v;\n";
      c += "  if (a >= ((int64_t)8 << 32)) return (int64_t)1 << 30;\n";
      c += "  p = " + P + "_tanh_table[a >> 29];\n";
      c += "  t = (a & 0x1FFFFFFF) << 1; /* position in the segment, Q30 */\n";
      c += "  v = p[3];\n";
      c += "  v = p[2] + " + P + "_round_shift(v * t, 30);\n";
      c += "  v = p[1] + " + P + "_round_shift(v * t, 30);\n";
      c += "  return p[0] + " + P + "_round_shift(v * t, 30);\n}\n";
    }
    if (uses(Activation::Tanh)) {
      c += "static int32_t " + P + "_tanh(int64_t x) {\n";
      c += "  const int32_t y = (int32_t)" + P + "_round_shift(" + P + "_tanh_q30(x < 0 ? -x : x), 14);\n";
      c += "  return x < 0 ? -y : y;\n}\n";
    }
    if (uses(Activation::Sigmoid)) {
      c += "/* sigmoid(x) = (1 + tanh(x / 2)) / 2 */\n";
      c += "static int32_t " + P + "_sigmoid(int64_t x) {\n";
      c += "  const int64_t h = " + P + "_tanh_q30((x < 0 ? -x : x) / 2);\n";
      c += "  return (int32_t)" + P + "_round_shift(((int64_t)1 << 30) + (x < 0 ? -h : h), 15);\n}\n";
    }
    c += "\n";
  }

  // 3c. reset and step.
  void functions(std::string& c) const {
    const std::size_t in = net.inputs, n = net.neurons, out = net.outputs;
    const std::string st = P + "_state";
    c += "void " + P + "_reset(" + st + " *s) {\n";
    if (n == 0) {
      c += "  (void)s;\n";
    } else {
      c += "  unsigned j;\n";
      c += "  for (j = 0; j < " + P + "_NEURONS; ++j) {\n    s->current[j] = 0;\n    s->next[j] = 0;\n  }\n";
    }
    c += "}\n\n";

    c += "/* One timestep, as ann::step (src/ann/rtnn.cpp, stepKernel):\n";
    c += " *  1. the input neurons' new states are the inputs (in == NULL: unchanged);\n";
    c += " *  2. each other neuron's new state is phi(sum of w * previous source state - theta),\n";
    c += " *     the links summed in the network file's order, one loop per activation run;\n";
    c += " *  3. all new states become current; the outputs are copied to out. */\n";
    c += "void " + P + "_step(" + st + " *s, const " + real + " *in, " + real + " *out) {\n";
    const bool anyRun = anyLoop();
    if (in > 0 || out > 0 || (anyRun && net.links() > 0))
      c += "  const " + real + " *const c = s->current; /* states after the last step */\n";
    if (n > 0) c += "  " + real + " *const n = s->next; /* new states */\n";
    if (in > 0 || out > 0) c += "  unsigned i;\n";
    if (n > 0) c += "  unsigned j;\n";
    if (anyRun && net.links() > 0) c += "  unsigned k;\n";
    if (anyRun) c += q16 ? "  int64_t acc; /* Q32.32 */\n" : "  " + real + " sum;\n";
    if (in == 0) c += "  (void)in;\n";
    if (out == 0) c += "  (void)out;\n";
    if (n == 0) c += "  (void)s;\n";
    if (in > 0) {
      if (opt.timing == InputTiming::Immediate) {
        c += "  /* Immediate input timing: the inputs are the input neurons' current states\n";
        c += "   * already, so the neurons they feed answer them in this timestep. */\n";
        c += "  if (in) {\n    for (i = 0; i < " + P + "_INPUTS; ++i) s->current[i] = in[i];\n  }\n";
      }
      c += "  /* 1. input neurons */\n";
      c += "  for (i = 0; i < " + P + "_INPUTS; ++i) n[i] = in ? in[i] : c[i];\n";
    }
    if (n > in) c += "  /* 2. the other neurons, by activation run */\n";
    for (const ActivationRun& run : net.runs) {
      const std::string name(toString(run.activation));
      for (std::uint32_t b = run.begin; b < run.end;) {
        if (constant(b)) {
          // No incoming links: the state is phi(0 - theta) at every step,
          // computed here by the very function annevo steps with (a compiler
          // would fold exp/tanh of a constant with its own, differently
          // rounded arithmetic).
          c += "  n[" + std::to_string(b) +
               "] = " + hexDouble(ActivationFunctions::apply(run.activation, 0.0 - net.theta[b])) + "; /* " + name +
               " of -theta: no incoming links */\n";
          ++b;
          continue;
        }
        std::uint32_t e = b;
        while (e < run.end && !constant(e)) ++e;
        c += "  for (j = " + std::to_string(b) + "; j < " + std::to_string(e) + "; ++j) { /* " + name + " */\n";
        c += q16 ? "    acc = 0;\n" : "    sum = 0;\n";
        if (net.links() > 0) {
          const std::string off = P + "_offsets[" + minus("j", in);
          c += "    for (k = " + off + "]; k < " + off + " + 1]; ++k) {\n";
          if (q16) {
            c += "      acc += (int64_t)" + P + "_weights[k] * c[" + P + "_sources[k]];\n";
          } else {
            // One statement per product: no compiler may fuse it into an FMA
            // under the C standard's contraction rules (clang's default).
            c += "      const " + real + " product = " + P + "_weights[k] * c[" + P + "_sources[k]];\n";
            c += "      sum += product;\n";
          }
          c += "    }\n";
        }
        const std::string theta = P + "_theta[" + minus("j", in) + "]";
        const std::string arg = q16 ? "acc - (int64_t)" + theta + " * 65536" : "sum - " + theta;
        const std::string fn = !q16 && run.activation == Activation::Linear ? std::string() : P + "_" + name;
        c += "    n[j] = " + fn + "(" + arg + ");\n  }\n";
        b = e;
      }
    }
    if (n > 0) c += "  /* 3. flush */\n  for (j = 0; j < " + P + "_NEURONS; ++j) s->current[j] = n[j];\n";
    if (out > 0)
      c += "  if (out) {\n    for (i = 0; i < " + P + "_OUTPUTS; ++i) out[i] = c[" + std::to_string(in) +
           " + i];\n  }\n";
    c += "}\n";
  }

  std::string source() const {
    std::string c;
    c += "/* " + P + ".c: a recurrent network (RTNN) exported by `annevo net export`.\n";
    c += " * " + summary() + ".\n";
    if (opt.type == CNumberType::Double)
      c += " * Equals annevo's own stepping bit for bit when built without -ffast-math and\n"
           " * without FMA contraction (gcc: -ffp-contract=off or -std=c99), with the same libm. */\n";
    else
      c += " * Error bounds against the double network: docs/real-robot.md. */\n";
    c += "#include \"" + P + ".h\"\n\n";
    if (anyLoop()) c += "#include <stdint.h>\n";
    if (usesLibm) c += "#include <math.h>\n";
    if (anyLoop() || usesLibm) c += "\n";
    tables(c);
    helpers(c);
    functions(c);
    return c;
  }
};

}  // namespace

CExport exportC(const RTNN& net, const CExportOptions& options, const std::string& netName) {
  if (const std::string bad = checkCPrefix(options.prefix); !bad.empty())
    throw annevo::UserError(bad + " (--prefix '" + options.prefix + "')");
  const Generator gen(net, options);
  if (gen.q16) gen.checkQ16(netName);
  return CExport{gen.header(), gen.source()};
}

void writeCExport(const CExport& code, const std::string& dir, const std::string& prefix) {
  if (const std::string bad = checkCPrefix(prefix); !bad.empty()) throw annevo::UserError(bad);
  std::error_code ec;
  if (dir.empty()) throw annevo::UserError("empty output folder name (-o)");
  if (!std::filesystem::is_directory(dir, ec))
    throw annevo::UserError("not a folder (the output folder must exist)", dir);
  const std::string base = (std::filesystem::path(dir) / prefix).string();
  const std::pair<std::string, std::string_view> files[] = {{base + ".h", code.header}, {base + ".c", code.source}};
  annevo::writeFilesAtomically(files);  // only regular files are replaced (docs/files.md)
}

}  // namespace ann
