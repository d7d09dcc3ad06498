// evo::SpeciatedAlgorithm<Genome> — the generation of NEAT and ONE-NEAT,
// written once (thesis 4.3.3, 4.3.4; neat_species.h has every step).
//
// doInit: a population of initialGenome()s, speciated against no
// representatives (the first genome founds the first species).
// doAsk:  every genome decode()d.
// doTell: 1. offspring per species, champions and parents (planReproduction);
//         2. representatives, a random member of each evaluated species;
//         3. beforeBreeding() (NEAT forgets the generation's innovations);
//         4. the offspring (breed, with mutate() and cross());
//         5. networks received from other robots (receive()), encoded as
//            genomes, join the new generation (which is larger by that many
//            for one generation; the next is PopulationSize again);
//         6. speciation of the new generation against the representatives:
//            a received genome joins a compatible species or founds one.
// The genome's representation, its mutation, crossover and distance are the
// subclass's; the random draws happen in this order for every subclass, so a
// subclass's results do not depend on this base.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "evo/algorithm.h"
#include "evo/neat_species.h"

namespace evo {

// What the generation needs beyond the genome's own operators.
struct SpeciationSettings {
  double compatibilityThreshold = 3.0;  // delta_t of thesis 4.3.3
  ReproductionConfig reproduction;
  double mateOnlyProbability = 0.2;  // crossover offspring left unmutated
};

template <class Genome>
class SpeciatedAlgorithm : public AbstractEvolutionAlgorithm {
 public:
  const std::vector<Genome>& population() const { return population_; }
  const std::vector<NeatSpecies>& species() const { return species_; }

 protected:
  SpeciatedAlgorithm(Problem problem, CommonConfig common, SpeciationSettings settings, std::uint64_t seed)
      : AbstractEvolutionAlgorithm(problem, common, seed), settings_(settings) {}

  // --- the subclass's genome ---------------------------------------------------------
  // Called first by doInit(), before any genome is made (no random draws).
  virtual void resetGenomeState() {}
  virtual Genome initialGenome(annevo::Rng& rng) = 0;
  virtual ann::RTNN decode(const Genome& genome) const = 0;
  virtual double distance(const Genome& a, const Genome& b) const = 0;
  virtual void mutate(Genome& genome, annevo::Rng& rng) = 0;
  virtual Genome cross(const Genome& mother, double motherFitness, const Genome& father, double fatherFitness,
                       annevo::Rng& rng) = 0;
  // Called once per generation, after the representatives are drawn and
  // before the first offspring is made.
  virtual void beforeBreeding() {}
  // A received network as a genome of this algorithm (no random draws), or
  // nullopt if it cannot be one. Called at the selection that takes it in,
  // after beforeBreeding() and the offspring.
  virtual std::optional<Genome> encode(const ann::RTNN& net) = 0;

  bool doReceive(const ann::RTNN& net, double /*senderFitness*/, std::uint64_t /*age*/) final {
    if (inbox_.size() >= common().populationSize) return false;
    inbox_.push_back(net);
    return true;
  }

  void doInit() final {
    resetGenomeState();
    progress_ = {};
    species_.clear();
    nextSpeciesId_ = 0;
    generationCount_ = 0;
    inbox_.clear();
    population_.clear();
    for (std::size_t k = 0; k < common().populationSize; ++k) population_.push_back(initialGenome(rng()));
    speciateGeneration({});
  }

  // Every generation has exactly PopulationSize genomes (allocateOffspring).
  EvaluationRange evaluationsAfter(std::size_t generations) const final {
    return fixedGenerations(generations, common().populationSize, common().populationSize);
  }

  std::vector<ann::RTNN> doAsk() final {
    std::vector<ann::RTNN> nets;
    nets.reserve(population_.size());
    for (const Genome& g : population_) nets.push_back(decode(g));
    return nets;
  }

  bool doTell(std::span<const double> fitness) final {
    annevo::Rng& r = rng();
    const std::vector<OffspringPlan> plans = planReproduction(species_, fitness, common().populationSize,
                                                              generationCount_, progress_, settings_.reproduction, r);
    std::vector<Genome> reps = pickRepresentatives(species_, population_, r);
    beforeBreeding();
    population_ = breed(
        plans, population_, fitness, settings_.mateOnlyProbability, r,
        [this](Genome& g, annevo::Rng& rg) { mutate(g, rg); },
        [this](const Genome& mother, double fm, const Genome& father, double ff, annevo::Rng& rg) {
          return cross(mother, fm, father, ff, rg);
        });
    for (const ann::RTNN& net : inbox_)
      if (std::optional<Genome> g = encode(net)) population_.push_back(std::move(*g));
    inbox_.clear();
    ++generationCount_;
    speciateGeneration(std::move(reps));
    return true;
  }

 private:
  void speciateGeneration(std::vector<Genome> representatives) {
    speciate(
        species_, std::move(representatives), population_,
        [this](const Genome& a, const Genome& b) { return distance(a, b); }, settings_.compatibilityThreshold,
        nextSpeciesId_, generationCount_);
  }

  SpeciationSettings settings_;
  std::vector<Genome> population_;
  std::vector<NeatSpecies> species_;
  std::vector<ann::RTNN> inbox_;  // received, for the next generation
  PopulationProgress progress_;
  int nextSpeciesId_ = 0;
  std::size_t generationCount_ = 0;
};

}  // namespace evo
