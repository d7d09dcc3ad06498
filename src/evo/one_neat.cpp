// ONE-NEAT (include/evo/one_neat.h; thesis 5.3.2, 6.1.3; design in docs/one-neat.md).
#include "evo/one_neat.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <set>
#include <unordered_map>
#include <unordered_set>

namespace evo {

namespace {

std::uint64_t linkKey(int from, int to) {
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(from)) << 32) | static_cast<std::uint32_t>(to);
}

int ioCount(const Problem& p) { return static_cast<int>(p.inputs + p.outputs); }
bool isInput(const Problem& p, int id) { return id >= 0 && id < static_cast<int>(p.inputs); }
bool isOutput(const Problem& p, int id) { return id >= static_cast<int>(p.inputs) && id < ioCount(p); }

// The hidden ids the genes use, ascending.
std::vector<int> hiddenOf(const OneNeatGenome& g, const Problem& p) {
  std::set<int> ids;
  for (const Chromosome& c : g.chromosomes)
    for (const LinkGene& l : c.genes) {
      if (l.from >= ioCount(p)) ids.insert(l.from);
      if (l.to >= ioCount(p)) ids.insert(l.to);
    }
  return {ids.begin(), ids.end()};
}

bool reaches(const OneNeatGenome& g, int start, int target) {
  std::vector<int> stack = {start};
  std::unordered_set<int> seen = {start};
  while (!stack.empty()) {
    const int n = stack.back();
    stack.pop_back();
    if (n == target) return true;
    for (const Chromosome& c : g.chromosomes)
      for (const LinkGene& l : c.genes)
        if (l.from == n && seen.insert(l.to).second) stack.push_back(l.to);
  }
  return false;
}

double clip(double v, double lo, double hi) { return std::clamp(v, lo, hi); }

}  // namespace

std::size_t OneNeatGenome::geneCount() const {
  std::size_t n = 0;
  for (const Chromosome& c : chromosomes) n += c.genes.size();
  return n;
}

std::vector<LinkGene> OneNeatGenome::allGenes() const {
  std::vector<LinkGene> all;
  for (const Chromosome& c : chromosomes) all.insert(all.end(), c.genes.begin(), c.genes.end());
  return all;
}

// --- configuration -------------------------------------------------------------------

std::vector<ParamSpec> OneNeatConfig::specs() {
  std::vector<ParamSpec> s = CommonConfig::specs(250);
  s.push_back(ParamSpec::boolean("MetaMutation", true,
                                 "self-adapt each chromosome's mutation modifiers log-normally (thesis 6.1.3)"));
  s.push_back(ParamSpec::integer("ChromosomeCount", 3, 1, 1000,
                                 "chromosomes per genome (thesis 6.1.3; 3 was best in table 6.9)"));
  s.push_back(ParamSpec::real("MetaTau", 0.2, 0.0, 10.0, "learning rate tau of m <- m exp(tau N(0,1))"));
  for (ParamSpec& p : neatSelectionSpecs(0.4, 3.0)) s.push_back(std::move(p));
  s.push_back(
      ParamSpec::real("WeightMutationProbability", 0.8, 0.0, 1.0, "a genome's weights are mutated (as NEAT's 80%)"));
  s.push_back(ParamSpec::real("WeightRate", 0.9, 0.001, 1.0,
                              "initial per-gene chance of a weight perturbation, per chromosome"));
  s.push_back(ParamSpec::real("WeightSigma", 1.0, 0.001, 1e6, "initial weight step size sigma, per chromosome"));
  s.push_back(ParamSpec::real("AddNodeProbability", 0.03, 0.0, 1.0, "add-node mutation (NEAT 0.03)"));
  s.push_back(ParamSpec::real("AddLinkProbability", 0.05, 0.0, 1.0, "add-link mutation (NEAT 0.05)"));
  s.push_back(ParamSpec::real("MoveGeneProbability", 0.05, 0.0, 1.0, "one gene moves to another chromosome"));
  s.push_back(ParamSpec::real("WeightCap", 8.0, 1e-9, 1e6, "|gene weight| is clipped to this (and sigma too)"));
  s.push_back(ParamSpec::real("InitialWeightRange", 1.0, 0.0, 1e6, "start and new-link weights U(-x, x)"));
  s.push_back(ParamSpec::boolean("AllowRecurrent", true, "add-link may close cycles, self-loops included"));
  s.push_back(ParamSpec::integer("AddLinkTries", 20, 1, 1000000, "random draws before add-link gives up"));
  s.push_back(ParamSpec::real("ReenableProbability", 0.25, 0.0, 1.0,
                              "a gene disabled in either parent is enabled in the child (NEAT: 25%)"));
  s.push_back(ParamSpec::real("MateOnlyProbability", 0.2, 0.0, 1.0, "a crossover child is not mutated"));
  s.push_back(ParamSpec::real("WeightScale", 1.0, 1e-9, 1e6, "decoded link weight = gene weight x this"));
  s.push_back(ParamSpec::integer("MaxNeuronId", 1 << 30, 1000, 2147483647LL,
                                 "new hidden neurons get random ids in [inputs + outputs, this]"));
  return s;
}

OneNeatConfig OneNeatConfig::from(const ParamSet& params) {
  OneNeatConfig c;
  c.metaMutation = params.getBool("MetaMutation");
  c.chromosomeCount = static_cast<std::size_t>(params.getInt("ChromosomeCount"));
  c.metaTau = params.getDouble("MetaTau");
  c.compatibility.c2 = params.getDouble("CompatibilityDisjoint");
  c.compatibility.c3 = params.getDouble("CompatibilityWeight");
  c.compatibility.smallGenome = static_cast<std::size_t>(params.getInt("SmallGenomeSize"));
  c.compatibilityThreshold = params.getDouble("CompatibilityThreshold");
  c.reproduction = reproductionConfigFrom(params);
  c.weightMutationProbability = params.getDouble("WeightMutationProbability");
  c.initial.weightRate = params.getDouble("WeightRate");
  c.initial.sigma = params.getDouble("WeightSigma");
  c.addNodeProbability = params.getDouble("AddNodeProbability");
  c.addLinkProbability = params.getDouble("AddLinkProbability");
  c.moveGeneProbability = params.getDouble("MoveGeneProbability");
  c.weightCap = params.getDouble("WeightCap");
  c.initialWeightRange = params.getDouble("InitialWeightRange");
  c.allowRecurrent = params.getBool("AllowRecurrent");
  c.addLinkTries = static_cast<int>(params.getInt("AddLinkTries"));
  c.reenableProbability = params.getDouble("ReenableProbability");
  c.mateOnlyProbability = params.getDouble("MateOnlyProbability");
  c.weightScale = params.getDouble("WeightScale");
  c.maxNeuronId = static_cast<int>(params.getInt("MaxNeuronId"));
  return c;
}

// --- genome ------------------------------------------------------------------------------

OneNeatGenome minimalOneNeatGenome(const Problem& problem, const OneNeatConfig& config, annevo::Rng& rng) {
  OneNeatGenome g;
  g.chromosomes.assign(config.chromosomeCount, Chromosome{config.initial, {}});
  const int in = static_cast<int>(problem.inputs);
  for (int i = 0; i < in; ++i)
    for (int o = 0; o < static_cast<int>(problem.outputs); ++o) {
      LinkGene l;
      l.from = i;
      l.to = in + o;
      l.weight = rng.uniform(-config.initialWeightRange, config.initialWeightRange);
      g.chromosomes[rng.index(config.chromosomeCount)].genes.push_back(l);
    }
  return g;
}

std::string checkOneNeatGenome(const OneNeatGenome& genome, const Problem& problem, std::size_t chromosomeCount) {
  if (genome.chromosomes.size() != chromosomeCount) return "wrong chromosome count";
  std::unordered_set<std::uint64_t> keys;
  const std::set<int> hidden(genome.hidden.begin(), genome.hidden.end());
  if (hidden.size() != genome.hidden.size() || !std::is_sorted(genome.hidden.begin(), genome.hidden.end()))
    return "hidden ids not ascending and unique";
  for (const Chromosome& c : genome.chromosomes) {
    const ChromosomeModifiers& m = c.modifiers;
    if (!(m.weightRate > 0 && m.weightRate <= 1 && m.sigma > 0 && std::isfinite(m.sigma)))
      return "modifier out of range";
    for (const LinkGene& l : c.genes) {
      const std::string name = std::to_string(l.from) + "->" + std::to_string(l.to);
      if (!keys.insert(linkKey(l.from, l.to)).second) return "two genes for link " + name;
      if (isOutput(problem, l.from) || l.from < 0) return "gene " + name + " out of an output";
      if (isInput(problem, l.to) || l.to < 0) return "gene " + name + " into an input";
      if (l.from >= ioCount(problem) && !hidden.count(l.from)) return "gene " + name + ": unknown source";
      if (l.to >= ioCount(problem) && !hidden.count(l.to)) return "gene " + name + ": unknown target";
      if (!std::isfinite(l.weight)) return "non-finite weight";
    }
  }
  if (hiddenOf(genome, problem) != genome.hidden) return "hidden ids differ from those the genes use";
  return {};
}

// --- mutation ----------------------------------------------------------------------------------

void metaMutateOneNeat(OneNeatGenome& genome, const OneNeatConfig& config, annevo::Rng& rng) {
  auto lognormal = [&](double m, double lo, double hi) {
    return clip(m * std::exp(config.metaTau * rng.normal()), lo, hi);
  };
  for (Chromosome& c : genome.chromosomes) {
    ChromosomeModifiers& m = c.modifiers;
    m.weightRate = lognormal(m.weightRate, 0.001, 1.0);
    m.sigma = lognormal(m.sigma, 0.001, config.weightCap);
  }
}

bool oneNeatAddNode(OneNeatGenome& genome, std::size_t chromosome, const Problem& problem, const OneNeatConfig& config,
                    annevo::Rng& rng) {
  std::vector<LinkGene>& genes = genome.chromosomes[chromosome].genes;
  std::vector<std::size_t> enabled;
  for (std::size_t k = 0; k < genes.size(); ++k)
    if (genes[k].enabled) enabled.push_back(k);
  if (enabled.empty()) return false;
  const std::size_t k = enabled[rng.index(enabled.size())];
  // A random, inheritable id; re-drawn while this genome already has it.
  int id;
  do {
    id = static_cast<int>(rng.uniformInt(ioCount(problem), config.maxNeuronId));
  } while (std::binary_search(genome.hidden.begin(), genome.hidden.end(), id));
  genes[k].enabled = false;
  const LinkGene old = genes[k];
  genes.push_back({old.from, id, 1.0, true});
  genes.push_back({id, old.to, old.weight, true});
  genome.hidden.insert(std::lower_bound(genome.hidden.begin(), genome.hidden.end(), id), id);
  return true;
}

bool oneNeatAddLink(OneNeatGenome& genome, std::size_t chromosome, const Problem& problem, const OneNeatConfig& config,
                    annevo::Rng& rng) {
  std::vector<int> sources, targets;
  for (int i = 0; i < static_cast<int>(problem.inputs); ++i) sources.push_back(i);
  for (int o = static_cast<int>(problem.inputs); o < ioCount(problem); ++o) targets.push_back(o);
  for (int h : genome.hidden) {
    sources.push_back(h);
    targets.push_back(h);
  }
  std::unordered_set<std::uint64_t> present;
  for (const Chromosome& c : genome.chromosomes)
    for (const LinkGene& l : c.genes) present.insert(linkKey(l.from, l.to));
  for (int t = 0; t < config.addLinkTries; ++t) {
    const int from = sources[rng.index(sources.size())];
    const int to = targets[rng.index(targets.size())];
    if (present.count(linkKey(from, to))) continue;
    if (!config.allowRecurrent && (from == to || reaches(genome, to, from))) continue;
    genome.chromosomes[chromosome].genes.push_back(
        {from, to, rng.uniform(-config.initialWeightRange, config.initialWeightRange), true});
    return true;
  }
  return false;
}

void oneNeatMutateWeights(OneNeatGenome& genome, const OneNeatConfig& config, annevo::Rng& rng) {
  for (Chromosome& c : genome.chromosomes)
    for (LinkGene& l : c.genes)
      if (rng.bernoulli(c.modifiers.weightRate))
        l.weight = clip(l.weight + rng.normal(0.0, c.modifiers.sigma), -config.weightCap, config.weightCap);
}

bool oneNeatMoveGene(OneNeatGenome& genome, annevo::Rng& rng) {
  const std::size_t total = genome.geneCount();
  if (genome.chromosomes.size() < 2 || total == 0) return false;
  std::size_t pick = rng.index(total), from = 0;
  while (pick >= genome.chromosomes[from].genes.size()) pick -= genome.chromosomes[from++].genes.size();
  std::size_t to = rng.index(genome.chromosomes.size() - 1);
  if (to >= from) ++to;
  std::vector<LinkGene>& src = genome.chromosomes[from].genes;
  genome.chromosomes[to].genes.push_back(src[pick]);
  src.erase(src.begin() + static_cast<std::ptrdiff_t>(pick));
  return true;
}

void mutateOneNeat(OneNeatGenome& genome, const Problem& problem, const OneNeatConfig& config, annevo::Rng& rng) {
  if (config.metaMutation) metaMutateOneNeat(genome, config, rng);
  const std::size_t c = rng.index(genome.chromosomes.size());
  if (rng.bernoulli(config.addNodeProbability)) {
    oneNeatAddNode(genome, c, problem, config, rng);
  } else if (rng.bernoulli(config.addLinkProbability)) {
    oneNeatAddLink(genome, c, problem, config, rng);
  } else if (rng.bernoulli(config.weightMutationProbability)) {
    oneNeatMutateWeights(genome, config, rng);
  }
  if (rng.bernoulli(config.moveGeneProbability)) oneNeatMoveGene(genome, rng);
}

// --- crossover -------------------------------------------------------------------------------

OneNeatGenome oneNeatCrossover(const OneNeatGenome& a, double fitnessA, const OneNeatGenome& b, double fitnessB,
                               const Problem& problem, const OneNeatConfig& config, annevo::Rng& rng) {
  // Equal fitness (common on plateaus such as XOR's saturated 9.0): the
  // smaller genome counts as the fitter one (as in Stanley's NEAT code); only
  // at equal size too are the genes of both parents inherited at random.
  // Without this rule, random neuron ids make every tie a union of two
  // unrelated structures and genomes bloat.
  bool bFitter = fitnessB > fitnessA;
  bool equal = fitnessA == fitnessB;
  if (equal && a.geneCount() != b.geneCount()) {
    bFitter = b.geneCount() < a.geneCount();
    equal = false;
  }
  const OneNeatGenome& fit = bFitter ? b : a;
  const OneNeatGenome& other = bFitter ? a : b;
  const std::size_t k = fit.chromosomes.size();
  // Where the other parent holds each gene: (chromosome, index).
  std::unordered_map<std::uint64_t, std::pair<std::size_t, std::size_t>> where;
  for (std::size_t c = 0; c < other.chromosomes.size(); ++c)
    for (std::size_t i = 0; i < other.chromosomes[c].genes.size(); ++i)
      where[linkKey(other.chromosomes[c].genes[i].from, other.chromosomes[c].genes[i].to)] = {c, i};

  OneNeatGenome child;
  child.chromosomes.resize(k);
  std::vector<bool> fromFit(k);
  for (std::size_t c = 0; c < k; ++c) {
    fromFit[c] = rng.bernoulli(0.5);
    child.chromosomes[c].modifiers = (fromFit[c] ? fit : other).chromosomes[c].modifiers;
  }
  std::unordered_set<std::uint64_t> inFit;
  for (std::size_t c = 0; c < k; ++c) {
    for (const LinkGene& g : fit.chromosomes[c].genes) {
      const std::uint64_t key = linkKey(g.from, g.to);
      inFit.insert(key);
      LinkGene out = g;
      auto it = where.find(key);
      if (it != where.end()) {
        const LinkGene& h = other.chromosomes[it->second.first].genes[it->second.second];
        // Linked (same chromosome): the chromosome's parent decides;
        // unlinked: an independent coin.
        const bool takeFit = it->second.first == c ? fromFit[c] : rng.bernoulli(0.5);
        out.weight = takeFit ? g.weight : h.weight;
        out.enabled = (g.enabled && h.enabled) || rng.bernoulli(config.reenableProbability);
      }
      child.chromosomes[c].genes.push_back(out);
    }
  }
  if (equal) {
    for (std::size_t c = 0; c < other.chromosomes.size(); ++c)
      for (const LinkGene& h : other.chromosomes[c].genes)
        if (!inFit.count(linkKey(h.from, h.to)) && rng.bernoulli(0.5)) child.chromosomes[c].genes.push_back(h);
  }
  child.hidden = hiddenOf(child, problem);
  return child;
}

double oneNeatDistance(const OneNeatGenome& a, const OneNeatGenome& b, const CompatibilityConfig& config) {
  std::unordered_map<std::uint64_t, double> weights;
  for (const Chromosome& c : a.chromosomes)
    for (const LinkGene& l : c.genes) weights[linkKey(l.from, l.to)] = l.weight;
  std::size_t matching = 0, disjoint = 0;
  double diff = 0.0;
  for (const Chromosome& c : b.chromosomes)
    for (const LinkGene& l : c.genes) {
      auto it = weights.find(linkKey(l.from, l.to));
      if (it == weights.end()) {
        ++disjoint;
      } else {
        ++matching;
        diff += std::abs(it->second - l.weight);
      }
    }
  const std::size_t na = a.geneCount(), nb = b.geneCount();
  disjoint += na - matching;
  const std::size_t larger = std::max(na, nb);
  const double n = larger < config.smallGenome ? 1.0 : static_cast<double>(larger);
  const double wbar = matching ? diff / static_cast<double>(matching) : 0.0;
  return config.c2 * static_cast<double>(disjoint) / n + config.c3 * wbar;
}

ann::RTNN decodeOneNeatGenome(const OneNeatGenome& genome, const Problem& problem, const CommonConfig& common,
                              double weightScale) {
  return decodeLinks(problem, common, genome.hidden, genome.allGenes(), weightScale);
}

// --- the algorithm -------------------------------------------------------------------------------

OneNeat::OneNeat(Problem problem, CommonConfig common, OneNeatConfig config, std::uint64_t seed)
    : SpeciatedAlgorithm(problem, common, config.speciation(), seed), config_(config) {}

OneNeatGenome OneNeat::initialGenome(annevo::Rng& rng) { return minimalOneNeatGenome(problem(), config_, rng); }

void OneNeat::writeGenome(annevo::StateWriter& out, const OneNeatGenome& genome) const {
  out.count(genome.chromosomes.size());
  for (const Chromosome& c : genome.chromosomes) {
    out.f64(c.modifiers.weightRate);
    out.f64(c.modifiers.sigma);
    out.count(c.genes.size());
    for (const LinkGene& g : c.genes) writeLinkGene(out, g);
  }
  out.count(genome.hidden.size());
  for (const int id : genome.hidden) out.i64(id);
}

OneNeatGenome OneNeat::readGenome(annevo::StateReader& in) const {
  const std::size_t at = in.position();
  OneNeatGenome genome;
  genome.chromosomes.resize(state::countOf(in, 24));
  for (Chromosome& c : genome.chromosomes) {
    c.modifiers.weightRate = in.f64();
    c.modifiers.sigma = in.f64();
    c.genes.resize(state::countOf(in, 25));
    for (LinkGene& g : c.genes) g = readLinkGene(in);
  }
  genome.hidden.resize(state::countOf(in, 8));
  for (int& id : genome.hidden) id = state::readInt(in, "a hidden neuron id");
  if (const std::string why = checkOneNeatGenome(genome, problem(), config_.chromosomeCount); !why.empty())
    in.failAt(at, "a ONE-NEAT genome", why);
  return genome;
}

ann::RTNN OneNeat::decode(const OneNeatGenome& genome) const {
  return decodeOneNeatGenome(genome, problem(), common(), config_.weightScale);
}

double OneNeat::distance(const OneNeatGenome& a, const OneNeatGenome& b) const {
  return oneNeatDistance(a, b, config_.compatibility);
}

void OneNeat::mutate(OneNeatGenome& genome, annevo::Rng& rng) { mutateOneNeat(genome, problem(), config_, rng); }

OneNeatGenome OneNeat::cross(const OneNeatGenome& mother, double motherFitness, const OneNeatGenome& father,
                             double fatherFitness, annevo::Rng& rng) {
  return oneNeatCrossover(mother, motherFitness, father, fatherFitness, problem(), config_, rng);
}

std::optional<OneNeatGenome> OneNeat::encode(const ann::RTNN& net) {
  OneNeatGenome g;
  g.chromosomes.assign(config_.chromosomeCount, Chromosome{config_.initial, {}});
  std::set<int> hidden;
  const int io = static_cast<int>(problem().inputs + problem().outputs);
  std::size_t k = 0;
  for (const ann::Link& l : net.links()) {
    LinkGene gene;
    gene.from = l.from, gene.to = l.to;
    gene.weight = clip(l.weight / config_.weightScale, -config_.weightCap, config_.weightCap);
    g.chromosomes[k++ % config_.chromosomeCount].genes.push_back(gene);
    for (int id : {l.from, l.to})
      if (id >= io) hidden.insert(id);
  }
  g.hidden.assign(hidden.begin(), hidden.end());
  if (!checkOneNeatGenome(g, problem(), config_.chromosomeCount).empty()) return std::nullopt;
  return g;
}

AlgorithmInfo oneNeatInfo() {
  AlgorithmInfo info;
  info.name = "one-neat";
  info.description =
      "ONE-NEAT: NEAT with chromosomes carrying self-adapted mutation modifiers, genes matched by neuron ids "
      "(thesis 5.3.2)";
  info.params = OneNeatConfig::specs();
  info.configure = [](const Problem& problem, const ParamSet& params) -> AlgorithmMaker {
    const CommonConfig common = CommonConfig::from(params);
    const OneNeatConfig config = OneNeatConfig::from(params);
    return [=](std::uint64_t seed) { return std::make_unique<OneNeat>(problem, common, config, seed); };
  };
  return info;
}

}  // namespace evo
