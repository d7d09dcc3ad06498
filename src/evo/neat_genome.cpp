// NEAT genome operations (include/evo/neat_genome.h; thesis 4.3).
#include "evo/neat_genome.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <unordered_set>

#include "evo/state_util.h"

namespace evo {

namespace {

std::uint64_t linkKey(int from, int to) {
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(from)) << 32) | static_cast<std::uint32_t>(to);
}

double clip(double w, double cap) { return std::clamp(w, -cap, cap); }

// Node genes of an offspring: the problem's inputs and outputs (taken from
// `io`, which holds them first), then every hidden node some gene uses.
std::vector<NodeGene> nodesFor(const std::vector<NodeGene>& io, const std::vector<ConnectionGene>& genes) {
  std::vector<NodeGene> nodes;
  for (const NodeGene& n : io)
    if (n.type != ann::NeuronType::Hidden) nodes.push_back(n);
  std::set<int> ioIds;
  for (const NodeGene& n : nodes) ioIds.insert(n.id);
  std::set<int> hidden;
  for (const ConnectionGene& g : genes) {
    if (!ioIds.count(g.from)) hidden.insert(g.from);
    if (!ioIds.count(g.to)) hidden.insert(g.to);
  }
  for (int id : hidden) nodes.push_back({id, ann::NeuronType::Hidden});
  return nodes;
}

ann::NeuronType typeOf(const NeatGenome& genome, int id) {
  for (const NodeGene& n : genome.nodes)
    if (n.id == id) return n.type;
  return ann::NeuronType::Hidden;
}

// True if `target` can be reached from `start` along the genome's genes
// (enabled or not: a disabled gene may be re-enabled by crossover).
bool reaches(const std::vector<ConnectionGene>& genes, int start, int target) {
  std::vector<int> stack = {start};
  std::unordered_set<int> seen = {start};
  while (!stack.empty()) {
    const int n = stack.back();
    stack.pop_back();
    if (n == target) return true;
    for (const ConnectionGene& g : genes)
      if (g.from == n && seen.insert(g.to).second) stack.push_back(g.to);
  }
  return false;
}

void insertByInnovation(std::vector<ConnectionGene>& genes, const ConnectionGene& gene) {
  auto at = std::lower_bound(genes.begin(), genes.end(), gene.innovation,
                             [](const ConnectionGene& g, std::int64_t i) { return g.innovation < i; });
  genes.insert(at, gene);
}

void insertHidden(NeatGenome& genome, int id) {
  auto at = std::find_if(genome.nodes.begin(), genome.nodes.end(),
                         [id](const NodeGene& n) { return n.type == ann::NeuronType::Hidden && n.id > id; });
  genome.nodes.insert(at, {id, ann::NeuronType::Hidden});
}

}  // namespace

bool NeatGenome::hasNode(int id) const {
  return std::any_of(nodes.begin(), nodes.end(), [id](const NodeGene& n) { return n.id == id; });
}

std::vector<int> NeatGenome::hiddenIds() const {
  std::vector<int> ids;
  for (const NodeGene& n : nodes)
    if (n.type == ann::NeuronType::Hidden) ids.push_back(n.id);
  return ids;
}

// --- innovation record -----------------------------------------------------------

std::int64_t InnovationRecord::link(int from, int to) {
  auto [it, inserted] = links_.try_emplace({from, to}, nextInnovation_);
  if (inserted) ++nextInnovation_;
  return it->second;
}

InnovationRecord::Split InnovationRecord::split(std::int64_t innovation, int from, int to) {
  auto it = splits_.find(innovation);
  if (it != splits_.end()) return it->second;
  Split s = freshSplit(from, to);
  splits_.emplace(innovation, s);
  return s;
}

InnovationRecord::Split InnovationRecord::freshSplit(int from, int to) {
  Split s;
  s.node = nextNode_++;
  s.inInnovation = nextInnovation_++;
  s.outInnovation = nextInnovation_++;
  // The split's links are innovations like any other: an add-link of the same
  // (from, to) in the same generation gets the same number.
  links_.emplace(std::pair{from, s.node}, s.inInnovation);
  links_.emplace(std::pair{s.node, to}, s.outInnovation);
  return s;
}

void InnovationRecord::forgetMutations() {
  links_.clear();
  splits_.clear();
}

// --- start and checks --------------------------------------------------------------

NeatGenome minimalNeatGenome(const Problem& problem, double weightRange, annevo::Rng& rng) {
  NeatGenome g;
  const int in = static_cast<int>(problem.inputs), out = static_cast<int>(problem.outputs);
  for (int i = 0; i < in; ++i) g.nodes.push_back({i, ann::NeuronType::Input});
  for (int o = 0; o < out; ++o) g.nodes.push_back({in + o, ann::NeuronType::Output});
  for (int i = 0; i < in; ++i)
    for (int o = 0; o < out; ++o) {
      ConnectionGene c;
      c.from = i;
      c.to = in + o;
      c.weight = rng.uniform(-weightRange, weightRange);
      c.innovation = static_cast<std::int64_t>(i) * out + o + 1;
      g.genes.push_back(c);
    }
  return g;
}

std::string checkNeatGenome(const NeatGenome& genome, const Problem& problem) {
  const int in = static_cast<int>(problem.inputs), out = static_cast<int>(problem.outputs);
  if (genome.nodes.size() < problem.inputs + problem.outputs) return "fewer nodes than inputs + outputs";
  for (int i = 0; i < in + out; ++i) {
    const NodeGene& n = genome.nodes[static_cast<std::size_t>(i)];
    const auto want = i < in ? ann::NeuronType::Input : ann::NeuronType::Output;
    if (n.id != i || n.type != want) return "node " + std::to_string(i) + " is not the expected input/output";
  }
  for (std::size_t k = problem.inputs + problem.outputs; k < genome.nodes.size(); ++k) {
    const NodeGene& n = genome.nodes[k];
    if (n.type != ann::NeuronType::Hidden) return "non-hidden node after the outputs";
    if (n.id < in + out) return "hidden node with an input/output id";
    if (k > problem.inputs + problem.outputs && genome.nodes[k - 1].id >= n.id)
      return "hidden nodes not in ascending id order";
  }
  std::unordered_set<std::uint64_t> keys;
  for (std::size_t k = 0; k < genome.genes.size(); ++k) {
    const ConnectionGene& g = genome.genes[k];
    if (k > 0 && genome.genes[k - 1].innovation >= g.innovation)
      return "innovations not strictly ascending at gene " + std::to_string(k);
    if (!genome.hasNode(g.from) || !genome.hasNode(g.to))
      return "gene " + std::to_string(g.innovation) + " names a missing node";
    if (typeOf(genome, g.to) == ann::NeuronType::Input) return "gene into an input";
    if (typeOf(genome, g.from) == ann::NeuronType::Output) return "gene out of an output";
    if (!keys.insert(linkKey(g.from, g.to)).second)
      return "two genes for link " + std::to_string(g.from) + "->" + std::to_string(g.to);
    if (!std::isfinite(g.weight)) return "non-finite weight";
  }
  return {};
}

// --- crossover (4.3.2) -----------------------------------------------------------------

NeatGenome neatCrossover(const NeatGenome& a, double fitnessA, const NeatGenome& b, double fitnessB,
                         const NeatCrossoverConfig& config, annevo::Rng& rng) {
  const bool average = rng.bernoulli(config.averageWeightsProbability);
  const bool equal = fitnessA == fitnessB;
  const bool aFitter = fitnessA > fitnessB;
  std::vector<ConnectionGene> genes;
  std::unordered_set<std::uint64_t> taken;
  auto take = [&](ConnectionGene g) {
    if (taken.insert(linkKey(g.from, g.to)).second) genes.push_back(g);
  };
  // Walk both gene lists in innovation order (they are sorted).
  std::size_t i = 0, j = 0;
  while (i < a.genes.size() || j < b.genes.size()) {
    const ConnectionGene* ga = i < a.genes.size() ? &a.genes[i] : nullptr;
    const ConnectionGene* gb = j < b.genes.size() ? &b.genes[j] : nullptr;
    if (ga && gb && ga->innovation == gb->innovation) {
      // Matching gene: weight from a random parent or the mean; a gene disabled
      // in either parent stays disabled unless re-enabled by chance.
      ConnectionGene g = rng.bernoulli(0.5) ? *ga : *gb;
      if (average) g.weight = 0.5 * (ga->weight + gb->weight);
      g.enabled = (ga->enabled && gb->enabled) || rng.bernoulli(config.reenableProbability);
      take(g);
      ++i, ++j;
    } else if (ga && (!gb || ga->innovation < gb->innovation)) {
      // Disjoint or excess gene of a.
      if (aFitter || (equal && rng.bernoulli(0.5))) take(*ga);
      ++i;
    } else {
      if ((!aFitter && !equal) || (equal && rng.bernoulli(0.5))) take(*gb);
      ++j;
    }
  }
  NeatGenome child;
  child.nodes = nodesFor(a.nodes, genes);
  child.genes = std::move(genes);
  return child;
}

// --- distance (equation 4.6) -------------------------------------------------------------

GeneComparison compareNeatGenomes(const NeatGenome& a, const NeatGenome& b, std::size_t smallGenome) {
  GeneComparison c;
  const std::int64_t maxA = a.genes.empty() ? 0 : a.genes.back().innovation;
  const std::int64_t maxB = b.genes.empty() ? 0 : b.genes.back().innovation;
  std::size_t i = 0, j = 0;
  double diff = 0.0;
  while (i < a.genes.size() || j < b.genes.size()) {
    const ConnectionGene* ga = i < a.genes.size() ? &a.genes[i] : nullptr;
    const ConnectionGene* gb = j < b.genes.size() ? &b.genes[j] : nullptr;
    if (ga && gb && ga->innovation == gb->innovation) {
      ++c.matching;
      diff += std::abs(ga->weight - gb->weight);
      ++i, ++j;
    } else if (ga && (!gb || ga->innovation < gb->innovation)) {
      // Excess: beyond the other genome's last innovation.
      (ga->innovation > maxB ? c.excess : c.disjoint)++;
      ++i;
    } else {
      (gb->innovation > maxA ? c.excess : c.disjoint)++;
      ++j;
    }
  }
  c.weightDifference = c.matching ? diff / static_cast<double>(c.matching) : 0.0;
  const std::size_t larger = std::max(a.genes.size(), b.genes.size());
  c.n = larger < smallGenome ? 1.0 : static_cast<double>(larger);
  return c;
}

double neatDistance(const NeatGenome& a, const NeatGenome& b, const CompatibilityConfig& config) {
  const GeneComparison c = compareNeatGenomes(a, b, config.smallGenome);
  return config.c1 * static_cast<double>(c.excess) / c.n + config.c2 * static_cast<double>(c.disjoint) / c.n +
         config.c3 * c.weightDifference;
}

// --- mutation (4.3.4) ---------------------------------------------------------------------

void mutateNeatWeights(NeatGenome& genome, const NeatMutationConfig& config, annevo::Rng& rng) {
  const double p = config.mutationPower;
  for (ConnectionGene& g : genome.genes) {
    if (rng.bernoulli(config.weightPerturbProbability))
      g.weight = clip(g.weight + rng.uniform(-p, p), config.weightCap);
    else
      g.weight = clip(rng.uniform(-p, p), config.weightCap);
  }
}

bool mutateNeatAddLink(NeatGenome& genome, InnovationRecord& record, const NeatMutationConfig& config,
                       annevo::Rng& rng) {
  std::vector<int> sources, targets;
  for (const NodeGene& n : genome.nodes) {
    if (n.type != ann::NeuronType::Output) sources.push_back(n.id);
    if (n.type != ann::NeuronType::Input) targets.push_back(n.id);
  }
  std::unordered_set<std::uint64_t> present;
  for (const ConnectionGene& g : genome.genes) present.insert(linkKey(g.from, g.to));
  for (int t = 0; t < config.addLinkTries; ++t) {
    const int from = sources[rng.index(sources.size())];
    const int to = targets[rng.index(targets.size())];
    if (present.count(linkKey(from, to))) continue;
    // Feed-forward only: the new link must not close a cycle (to ->* from).
    if (!config.allowRecurrent && (from == to || reaches(genome.genes, to, from))) continue;
    ConnectionGene g;
    g.from = from;
    g.to = to;
    g.weight = clip(rng.uniform(-config.mutationPower, config.mutationPower), config.weightCap);
    g.innovation = record.link(from, to);
    insertByInnovation(genome.genes, g);
    return true;
  }
  return false;
}

bool mutateNeatAddNode(NeatGenome& genome, InnovationRecord& record, annevo::Rng& rng) {
  std::vector<std::size_t> enabled;
  for (std::size_t k = 0; k < genome.genes.size(); ++k)
    if (genome.genes[k].enabled) enabled.push_back(k);
  if (enabled.empty()) return false;
  const std::size_t k = enabled[rng.index(enabled.size())];
  const ConnectionGene old = genome.genes[k];
  InnovationRecord::Split s = record.split(old.innovation, old.from, old.to);
  // This genome split the connection before (it was re-enabled since): the
  // recorded node is taken, so this is a new innovation.
  if (genome.hasNode(s.node)) s = record.freshSplit(old.from, old.to);
  genome.genes[k].enabled = false;
  insertHidden(genome, s.node);
  ConnectionGene in, out;
  in.from = old.from, in.to = s.node, in.weight = 1.0, in.innovation = s.inInnovation;
  out.from = s.node, out.to = old.to, out.weight = old.weight, out.innovation = s.outInnovation;
  insertByInnovation(genome.genes, in);
  insertByInnovation(genome.genes, out);
  return true;
}

void mutateNeat(NeatGenome& genome, InnovationRecord& record, const NeatMutationConfig& config,
                annevo::Rng& rng) {
  if (rng.bernoulli(config.addNodeProbability)) {
    mutateNeatAddNode(genome, record, rng);
  } else if (rng.bernoulli(config.addLinkProbability)) {
    mutateNeatAddLink(genome, record, config, rng);
  } else if (rng.bernoulli(config.weightMutationProbability)) {
    mutateNeatWeights(genome, config, rng);
  }
}

// --- decoding ------------------------------------------------------------------------------

ann::RTNN decodeLinks(const Problem& problem, const CommonConfig& common, const std::vector<int>& hidden,
                      const std::vector<LinkGene>& genes, double weightScale) {
  ann::RTNN net(problem.inputs, problem.outputs, common.outputActivation);
  for (int id : hidden) net.addHiddenNeuron(common.hiddenActivation, 0.0, id);
  for (const LinkGene& g : genes)
    if (g.enabled) net.addLink(g.from, g.to, g.weight * weightScale);
  return net;
}

ann::RTNN decodeNeatGenome(const NeatGenome& genome, const Problem& problem, const CommonConfig& common,
                           double weightScale) {
  std::vector<LinkGene> links(genome.genes.begin(), genome.genes.end());
  return decodeLinks(problem, common, genome.hiddenIds(), links, weightScale);
}

}  // namespace evo

// --- saved state -------------------------------------------------------------------

namespace evo {

void InnovationRecord::save(annevo::StateWriter& out) const {
  out.i64(nextNode_);
  out.i64(nextInnovation_);
  out.count(links_.size());
  for (const auto& [key, innovation] : links_) {
    out.i64(key.first);
    out.i64(key.second);
    out.i64(innovation);
  }
  out.count(splits_.size());
  for (const auto& [innovation, s] : splits_) {
    out.i64(innovation);
    out.i64(s.node);
    out.i64(s.inInnovation);
    out.i64(s.outInnovation);
  }
}

void InnovationRecord::load(annevo::StateReader& in) {
  InnovationRecord r;
  r.nextNode_ = state::readInt(in, "the next node id");
  r.nextInnovation_ = in.i64();
  const std::size_t links = state::countOf(in, 24);
  for (std::size_t k = 0; k < links; ++k) {
    const int from = state::readInt(in, "a link source");
    const int to = state::readInt(in, "a link target");
    r.links_[{from, to}] = in.i64();
  }
  const std::size_t splits = state::countOf(in, 32);
  for (std::size_t k = 0; k < splits; ++k) {
    const std::int64_t innovation = in.i64();
    Split s;
    s.node = state::readInt(in, "a split's node id");
    s.inInnovation = in.i64();
    s.outInnovation = in.i64();
    r.splits_[innovation] = s;
  }
  *this = std::move(r);
}

void writeLinkGene(annevo::StateWriter& out, const LinkGene& gene) {
  out.i64(gene.from);
  out.i64(gene.to);
  out.f64(gene.weight);
  out.boolean(gene.enabled);
}

LinkGene readLinkGene(annevo::StateReader& in) {
  LinkGene g;
  g.from = state::readInt(in, "a gene's source id");
  g.to = state::readInt(in, "a gene's target id");
  g.weight = in.f64();
  g.enabled = in.boolean();
  return g;
}

void writeNeatGenome(annevo::StateWriter& out, const NeatGenome& genome) {
  out.count(genome.nodes.size());
  for (const NodeGene& n : genome.nodes) {
    out.i64(n.id);
    out.u64(static_cast<std::uint64_t>(n.type));
  }
  out.count(genome.genes.size());
  for (const ConnectionGene& c : genome.genes) {
    writeLinkGene(out, c);
    out.i64(c.innovation);
  }
}

NeatGenome readNeatGenome(annevo::StateReader& in, const Problem& problem) {
  const std::size_t at = in.position();
  NeatGenome g;
  g.nodes.resize(state::countOf(in, 16));
  for (NodeGene& n : g.nodes) {
    n.id = state::readInt(in, "a node id");
    n.type = static_cast<ann::NeuronType>(state::readInt(in, "a node type", 0, 2));
  }
  g.genes.resize(state::countOf(in, 33));
  for (ConnectionGene& c : g.genes) {
    static_cast<LinkGene&>(c) = readLinkGene(in);
    c.innovation = in.i64();
  }
  if (const std::string why = checkNeatGenome(g, problem); !why.empty()) in.failAt(at, "a NEAT genome", why);
  return g;
}

}  // namespace evo
