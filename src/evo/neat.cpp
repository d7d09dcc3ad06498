// NEAT (include/evo/neat.h; thesis 4.3). Defaults are the NEAT paper's
// (Stanley & Miikkulainen 2002, section 4.1) and, where the paper is silent,
// those of Stanley's NEAT C++ package (xor/pole parameter files).
#include "evo/neat.h"

#include <algorithm>
#include <map>
#include <memory>

namespace evo {

std::vector<ParamSpec> neatSelectionSpecs(double c3, double threshold) {
  return {
      ParamSpec::real("CompatibilityDisjoint", 1.0, 0.0, 1e6, "c2 of eq. 4.6 (disjoint genes; NEAT paper 1.0)"),
      ParamSpec::real(
          "CompatibilityWeight", c3, 0.0, 1e6,
          "c3 of eq. 4.6 (mean weight difference; NEAT paper 0.4, 3.0 for the double pole without velocities)"),
      ParamSpec::real("CompatibilityThreshold", threshold, 1e-9, 1e6,
                      "delta_t of thesis 4.3.3 (NEAT paper 3.0, 4.0 for the double pole without velocities)"),
      ParamSpec::integer("SmallGenomeSize", 20, 0, 1000000,
                         "N of eq. 4.6 is 1 when both genomes have fewer genes than this (NEAT paper: 20)"),
      ParamSpec::real("SurvivalThreshold", 0.2, 0.0, 1.0,
                      "the best floor(x |S|) + 1 members of a species may be parents (Stanley's NEAT 0.2)"),
      ParamSpec::real("MutateOnlyProbability", 0.25, 0.0, 1.0,
                      "offspring by mutation without crossover (NEAT paper 25%)"),
      ParamSpec::real("InterspeciesMatingRate", 0.001, 0.0, 1.0,
                      "second parent from another species (NEAT paper 0.001)"),
      ParamSpec::integer(
          "ChampionMinSpeciesSize", 6, 1, 1000000,
          "a species with at least this many members keeps its champion unchanged (NEAT paper: more than 5)"),
      ParamSpec::integer("SpeciesDropoffAge", 15, 1, 1000000,
                         "generations without improvement after which a species stops reproducing (NEAT paper 15)"),
      ParamSpec::integer("PopulationDropoffAge", 20, 0, 1000000,
                         "generations without improvement of the best after which only the two best species "
                         "reproduce (NEAT paper 20; 0: off)"),
  };
}

ReproductionConfig reproductionConfigFrom(const ParamSet& params) {
  ReproductionConfig r;
  r.survivalThreshold = params.getDouble("SurvivalThreshold");
  r.mutateOnlyProbability = params.getDouble("MutateOnlyProbability");
  r.interspeciesMatingRate = params.getDouble("InterspeciesMatingRate");
  r.championMinSize = static_cast<std::size_t>(params.getInt("ChampionMinSpeciesSize"));
  r.speciesDropoffAge = static_cast<std::size_t>(params.getInt("SpeciesDropoffAge"));
  r.populationDropoffAge = static_cast<std::size_t>(params.getInt("PopulationDropoffAge"));
  return r;
}

std::vector<ParamSpec> NeatConfig::specs() {
  std::vector<ParamSpec> s = CommonConfig::specs(150);
  // The NEAT paper's units (section 4.1): 1 / (1 + exp(-4.9 x)) everywhere,
  // here sigmoid neurons with WeightScale 4.9.
  for (ParamSpec& p : s)
    if (p.name == "HiddenActivation" || p.name == "OutputActivation") {
      p = p.withDefault("sigmoid");
      p.description += "; NEAT paper: sigmoid (with WeightScale 4.9)";
    }
  s.push_back(ParamSpec::real("CompatibilityExcess", 1.0, 0.0, 1e6, "c1 of eq. 4.6 (excess genes; NEAT paper 1.0)"));
  for (ParamSpec& p : neatSelectionSpecs(0.4, 3.0)) s.push_back(std::move(p));
  s.push_back(
      ParamSpec::real("WeightMutationProbability", 0.8, 0.0, 1.0, "a genome's weights are mutated (NEAT paper 80%)"));
  s.push_back(ParamSpec::real("WeightPerturbProbability", 0.9, 0.0, 1.0,
                              "per weight: perturbed, else replaced (NEAT paper 90% / 10%)"));
  s.push_back(ParamSpec::real("MutationPower", 2.5, 0.0, 1e6,
                              "perturbations and new weights are U(-x, x) (Stanley's NEAT weigh_mut_power 2.5)"));
  s.push_back(ParamSpec::real("WeightCap", 8.0, 1e-9, 1e6, "|gene weight| is clipped to this (Stanley's NEAT: 8)"));
  s.push_back(ParamSpec::real("InitialWeightRange", 1.0, 0.0, 1e6, "start weights U(-x, x)"));
  s.push_back(ParamSpec::real("AddNodeProbability", 0.03, 0.0, 1.0, "add-node mutation (NEAT paper 0.03)"));
  s.push_back(ParamSpec::real("AddLinkProbability", 0.05, 0.0, 1.0,
                              "add-connection mutation (NEAT paper 0.05; 0.3 for large populations)"));
  s.push_back(ParamSpec::boolean("AllowRecurrent", true, "add-connection may close cycles, self-loops included"));
  s.push_back(ParamSpec::integer("AddLinkTries", 20, 1, 1000000, "random draws before add-connection gives up"));
  s.push_back(ParamSpec::real("AverageWeightsProbability", 0.4, 0.0, 1.0,
                              "a crossover averages matching weights, else picks each at random (Stanley's NEAT 0.4)"));
  s.push_back(
      ParamSpec::real("ReenableProbability", 0.25, 0.0, 1.0,
                      "a gene disabled in either parent is enabled in the child (NEAT paper: disabled with 75%)"));
  s.push_back(ParamSpec::real("MateOnlyProbability", 0.2, 0.0, 1.0,
                              "a crossover child is not mutated (Stanley's NEAT mate_only_prob 0.2)"));
  s.push_back(ParamSpec::real("WeightScale", 4.9, 1e-9, 1e6,
                              "decoded link weight = gene weight x this; 4.9 with sigmoid neurons is NEAT's "
                              "1/(1+exp(-4.9x))"));
  s.push_back(ParamSpec::choice("InnovationMemory", "generation", {"generation", "run"},
                                "identical structural mutations share innovation numbers within a generation "
                                "(NEAT paper) or within the whole run (thesis 4.3.2)"));
  return s;
}

NeatConfig NeatConfig::from(const ParamSet& params) {
  NeatConfig c;
  c.compatibility.c1 = params.getDouble("CompatibilityExcess");
  c.compatibility.c2 = params.getDouble("CompatibilityDisjoint");
  c.compatibility.c3 = params.getDouble("CompatibilityWeight");
  c.compatibility.smallGenome = static_cast<std::size_t>(params.getInt("SmallGenomeSize"));
  c.compatibilityThreshold = params.getDouble("CompatibilityThreshold");
  c.reproduction = reproductionConfigFrom(params);
  c.mutation.weightMutationProbability = params.getDouble("WeightMutationProbability");
  c.mutation.weightPerturbProbability = params.getDouble("WeightPerturbProbability");
  c.mutation.mutationPower = params.getDouble("MutationPower");
  c.mutation.weightCap = params.getDouble("WeightCap");
  c.mutation.addNodeProbability = params.getDouble("AddNodeProbability");
  c.mutation.addLinkProbability = params.getDouble("AddLinkProbability");
  c.mutation.allowRecurrent = params.getBool("AllowRecurrent");
  c.mutation.addLinkTries = static_cast<int>(params.getInt("AddLinkTries"));
  c.initialWeightRange = params.getDouble("InitialWeightRange");
  c.crossover.averageWeightsProbability = params.getDouble("AverageWeightsProbability");
  c.crossover.reenableProbability = params.getDouble("ReenableProbability");
  c.mateOnlyProbability = params.getDouble("MateOnlyProbability");
  c.weightScale = params.getDouble("WeightScale");
  c.runWideInnovations = params.getString("InnovationMemory") == "run";
  return c;
}

Neat::Neat(Problem problem, CommonConfig common, NeatConfig config, std::uint64_t seed)
    : SpeciatedAlgorithm(problem, common, config.speciation(), seed), config_(config) {}

void Neat::resetGenomeState() {
  const Problem& p = problem();
  record_ =
      InnovationRecord(static_cast<int>(p.inputs + p.outputs), static_cast<std::int64_t>(p.inputs * p.outputs) + 1);
}

NeatGenome Neat::initialGenome(annevo::Rng& rng) {
  return minimalNeatGenome(problem(), config_.initialWeightRange, rng);
}

void Neat::writeGenome(annevo::StateWriter& out, const NeatGenome& genome) const { writeNeatGenome(out, genome); }

NeatGenome Neat::readGenome(annevo::StateReader& in) const { return readNeatGenome(in, problem()); }

ann::RTNN Neat::decode(const NeatGenome& genome) const {
  return decodeNeatGenome(genome, problem(), common(), config_.weightScale);
}

double Neat::distance(const NeatGenome& a, const NeatGenome& b) const {
  return neatDistance(a, b, config_.compatibility);
}

void Neat::mutate(NeatGenome& genome, annevo::Rng& rng) { mutateNeat(genome, record_, config_.mutation, rng); }

NeatGenome Neat::cross(const NeatGenome& mother, double motherFitness, const NeatGenome& father, double fatherFitness,
                       annevo::Rng& rng) {
  return neatCrossover(mother, motherFitness, father, fatherFitness, config_.crossover, rng);
}

// Innovations are remembered for one generation (the NEAT paper) unless
// InnovationMemory = run (thesis 4.3.2).
void Neat::beforeBreeding() {
  if (!config_.runWideInnovations) record_.forgetMutations();
}

std::optional<NeatGenome> Neat::encode(const ann::RTNN& net) {
  const Problem& p = problem();
  const int in = static_cast<int>(p.inputs), io = static_cast<int>(p.inputs + p.outputs);
  NeatGenome g;
  for (int i = 0; i < io; ++i) g.nodes.push_back({i, i < in ? ann::NeuronType::Input : ann::NeuronType::Output});
  std::map<int, int> ids;  // sender's hidden id -> this run's
  for (const ann::Neuron& n : net.neurons())
    if (n.type == ann::NeuronType::Hidden) {
      ids[n.id] = record_.freshNode();
      g.nodes.push_back({ids[n.id], ann::NeuronType::Hidden});
    }
  const double cap = config_.mutation.weightCap;
  for (const ann::Link& l : net.links()) {
    ConnectionGene c;
    c.from = l.from < io ? l.from : ids.at(l.from);
    c.to = l.to < io ? l.to : ids.at(l.to);
    c.weight = std::clamp(l.weight / config_.weightScale, -cap, cap);
    // minimalNeatGenome's numbering of the input-to-output links.
    c.innovation = l.from < in && l.to < io ? static_cast<std::int64_t>(l.from) * static_cast<std::int64_t>(p.outputs) +
                                                  (l.to - in) + 1
                                            : record_.link(c.from, c.to);
    g.genes.push_back(c);
  }
  std::sort(g.genes.begin(), g.genes.end(),
            [](const ConnectionGene& a, const ConnectionGene& b) { return a.innovation < b.innovation; });
  if (!checkNeatGenome(g, p).empty()) return std::nullopt;
  return g;
}

AlgorithmInfo neatInfo() {
  AlgorithmInfo info;
  info.name = "neat";
  info.description = "NEAT: speciated crossover of innovation-numbered genomes grown from minimal nets (thesis 4.3)";
  info.params = NeatConfig::specs();
  info.configure = [](const Problem& problem, const ParamSet& params) -> AlgorithmMaker {
    const CommonConfig common = CommonConfig::from(params);
    const NeatConfig config = NeatConfig::from(params);
    return [=](std::uint64_t seed) { return std::make_unique<Neat>(problem, common, config, seed); };
  };
  return info;
}

}  // namespace evo
