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
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "ann/rtnn_state.h"
#include "annevo/state_io.h"
#include "evo/algorithm.h"
#include "evo/neat_species.h"
#include "evo/state_util.h"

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
  // Saved state: one genome (readGenome checks it, in.fail() if it is not a
  // genome of this problem), and the subclass's state besides the genomes
  // (NEAT: its innovation record).
  virtual void writeGenome(annevo::StateWriter& out, const Genome& genome) const = 0;
  virtual Genome readGenome(annevo::StateReader& in) const = 0;
  virtual void saveGenomeState(annevo::StateWriter& /*out*/) const {}
  virtual void loadGenomeState(annevo::StateReader& /*in*/) {}

  // The generation's genomes, species, stagnation records and received
  // networks, then saveGenomeState().
  void doSaveState(annevo::StateWriter& out) const final {
    out.count(population_.size());
    for (const Genome& g : population_) writeGenome(out, g);
    out.count(species_.size());
    for (const NeatSpecies& s : species_) {
      out.i64(s.id);
      out.count(s.members.size());
      for (const std::size_t m : s.members) out.u64(m);
      out.f64(s.bestFitness);
      out.u64(s.lastImprovement);
    }
    out.count(inbox_.size());
    for (const ann::RTNN& net : inbox_) ann::writeRtnn(out, net);
    out.f64(progress_.bestFitness);
    out.u64(progress_.lastImprovement);
    out.i64(nextSpeciesId_);
    out.u64(generationCount_);
    saveGenomeState(out);
  }

  void doLoadState(annevo::StateReader& in) final {
    std::vector<Genome> population;
    const std::size_t sizeAt = in.position();
    const std::size_t size = state::countOf(in, 8);
    if (!handedOut().empty() && size != handedOut().size())
      in.failAt(sizeAt, "the " + std::to_string(handedOut().size()) + " genomes of the batch handed out",
                std::to_string(size));
    for (std::size_t k = 0; k < size; ++k) population.push_back(readGenome(in));
    std::vector<NeatSpecies> species(state::countOf(in, 32));
    std::size_t members = 0;
    for (NeatSpecies& s : species) {
      const std::size_t at = in.position();
      const std::int64_t id = in.i64();
      if (id < 0 || id > std::numeric_limits<int>::max()) in.failAt(at, "a species id", std::to_string(id));
      s.id = static_cast<int>(id);
      s.members.resize(state::countOf(in, 8));
      for (std::size_t& m : s.members) {
        const std::size_t mAt = in.position();
        m = in.u64();
        if (m >= population.size())
          in.failAt(mAt, "a member index below " + std::to_string(population.size()), std::to_string(m));
      }
      if (s.members.empty()) in.fail("a species with members", "species " + std::to_string(s.id) + " without");
      members += s.members.size();
      s.bestFitness = in.f64();
      s.lastImprovement = in.u64();
    }
    if (members != population.size())
      in.fail(std::to_string(population.size()) + " species members (every genome once)", std::to_string(members));
    std::vector<ann::RTNN> inbox;
    const std::size_t waiting = in.count(common().populationSize);
    for (std::size_t k = 0; k < waiting; ++k) inbox.push_back(state::readNet(in, problem()));
    PopulationProgress progress;
    progress.bestFitness = in.f64();
    progress.lastImprovement = in.u64();
    const std::size_t idAt = in.position();
    const std::int64_t nextSpeciesId = in.i64();
    if (nextSpeciesId < 0 || nextSpeciesId > std::numeric_limits<int>::max())
      in.failAt(idAt, "the next species id", std::to_string(nextSpeciesId));
    const std::uint64_t generationCount = in.u64();
    loadGenomeState(in);
    population_ = std::move(population);
    species_ = std::move(species);
    inbox_ = std::move(inbox);
    progress_ = progress;
    nextSpeciesId_ = static_cast<int>(nextSpeciesId);
    generationCount_ = static_cast<std::size_t>(generationCount);
  }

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
