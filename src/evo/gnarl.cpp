// GNARL: configuration, the network operators and both selection schemes
// (include/evo/gnarl.h; thesis 4.2 and 5.3.2; Angeline, Saunders & Pollack
// 1994). Every interpretation is explained in docs/gnarl.md.
#include "evo/gnarl.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <memory>
#include <numeric>
#include <type_traits>
#include <utility>

#include "evo/state_util.h"

namespace evo {

// ---------------------------------------------------------------------------
// Configuration
// ---------------------------------------------------------------------------

std::vector<ParamSpec> GnarlConfig::specs() {
  constexpr long long big = 1000000;
  std::vector<ParamSpec> s = CommonConfig::specs(250);
  const GnarlConfig d;
  auto integer = [&](const char* name, int def, const char* what) {
    s.push_back(ParamSpec::integer(name, def, 0, big, what));
  };
  integer("MinHidden", d.minHidden, "fewest hidden neurons of an initial network (thesis 4.2.1 hmin)");
  integer("MaxHidden", d.maxHidden, "most hidden neurons of an initial network (thesis 4.2.1 hmax)");
  integer("MinLinks", d.minLinks, "fewest links of an initial network (thesis 4.2.1 lmin)");
  integer("MaxLinks", d.maxLinks, "most links of an initial network (thesis 4.2.1 lmax)");
  integer("MinLinksRemove", d.minLinksRemove, "Dmin of eq. 4.5 for removing links (thesis table 6.6)");
  integer("MaxLinksRemove", d.maxLinksRemove, "Dmax of eq. 4.5 for removing links (thesis table 6.6)");
  integer("MinLinksAdd", d.minLinksAdd, "Dmin of eq. 4.5 for adding links (thesis table 6.6)");
  integer("MaxLinksAdd", d.maxLinksAdd, "Dmax of eq. 4.5 for adding links (thesis table 6.6)");
  integer("MinNeuronsRemove", d.minNeuronsRemove, "Dmin of eq. 4.5 for removing neurons (thesis table 6.6)");
  integer("MaxNeuronsRemove", d.maxNeuronsRemove, "Dmax of eq. 4.5 for removing neurons (thesis table 6.6)");
  integer("MinNeuronsAdd", d.minNeuronsAdd, "Dmin of eq. 4.5 for adding neurons (thesis table 6.6)");
  integer("MaxNeuronsAdd", d.maxNeuronsAdd, "Dmax of eq. 4.5 for adding neurons (thesis table 6.6)");
  s.push_back(ParamSpec::real("LikelihoodParam", d.likelihood, 0.0, 1.0,
                              "probability that each structural mutation type is applied (thesis table 6.6)"));
  s.push_back(ParamSpec::real("Alpha", d.alpha, 0.0, 1e6,
                              "alpha of eq. 4.4: weight change variance is Alpha x T^ (thesis table 6.6)"));
  s.push_back(ParamSpec::real("MaxFitness", d.maxFitness, 1e-9, 1e300,
                              "fmax of eq. 4.2 (thesis table 6.6; default: the task's maximum when finite)"));
  return s;
}

void GnarlConfig::validate(const std::string& context) const {
  auto pair = [&](const char* minName, int minValue, const char* maxName, int maxValue) {
    if (minValue > maxValue)
      throw annevo::UserError(context + ": " + minName + " = " + std::to_string(minValue) + " is greater than " +
                              maxName + " = " + std::to_string(maxValue) + "; expected " + minName + " <= " + maxName);
  };
  pair("MinHidden", minHidden, "MaxHidden", maxHidden);
  pair("MinLinks", minLinks, "MaxLinks", maxLinks);
  pair("MinLinksRemove", minLinksRemove, "MaxLinksRemove", maxLinksRemove);
  pair("MinLinksAdd", minLinksAdd, "MaxLinksAdd", maxLinksAdd);
  pair("MinNeuronsRemove", minNeuronsRemove, "MaxNeuronsRemove", maxNeuronsRemove);
  pair("MinNeuronsAdd", minNeuronsAdd, "MaxNeuronsAdd", maxNeuronsAdd);
  if (minHidden < 0 || minLinks < 0 || minLinksRemove < 0 || minLinksAdd < 0 || minNeuronsRemove < 0 ||
      minNeuronsAdd < 0)
    throw annevo::UserError(context + ": GNARL counts must not be negative");
  if (!(likelihood >= 0.0 && likelihood <= 1.0))
    throw annevo::UserError(context + ": LikelihoodParam must be in [0, 1]");
  if (!(alpha >= 0.0) || !std::isfinite(alpha)) throw annevo::UserError(context + ": Alpha must be >= 0");
  if (!(maxFitness > 0.0) || !std::isfinite(maxFitness))
    throw annevo::UserError(context + ": MaxFitness must be a finite number > 0");
}

GnarlConfig GnarlConfig::from(const ParamSet& params, const Problem& problem, const std::string& context) {
  GnarlConfig c;
  auto get = [&](const char* name) { return static_cast<int>(params.getInt(name)); };
  c.minHidden = get("MinHidden");
  c.maxHidden = get("MaxHidden");
  c.minLinks = get("MinLinks");
  c.maxLinks = get("MaxLinks");
  c.minLinksRemove = get("MinLinksRemove");
  c.maxLinksRemove = get("MaxLinksRemove");
  c.minLinksAdd = get("MinLinksAdd");
  c.maxLinksAdd = get("MaxLinksAdd");
  c.minNeuronsRemove = get("MinNeuronsRemove");
  c.maxNeuronsRemove = get("MaxNeuronsRemove");
  c.minNeuronsAdd = get("MinNeuronsAdd");
  c.maxNeuronsAdd = get("MaxNeuronsAdd");
  c.likelihood = params.getDouble("LikelihoodParam");
  c.alpha = params.getDouble("Alpha");
  // fmax: as given; else the task's own maximum (e.g. the pole tasks'
  // 100,000 steps, or the Gruau fitness's bound); else table 6.6's value.
  if (params.wasGiven("MaxFitness") || !std::isfinite(problem.maxFitness) || problem.maxFitness <= 0.0)
    c.maxFitness = params.getDouble("MaxFitness");
  else
    c.maxFitness = problem.maxFitness;
  if (params.getInt("PopulationSize") < 2)
    throw annevo::UserError(context + ": PopulationSize = " + std::to_string(params.getInt("PopulationSize")) +
                            ": GNARL needs at least 2 networks (parents and offspring)");
  c.validate(context);
  return c;
}

// ---------------------------------------------------------------------------
// GnarlMutator
// ---------------------------------------------------------------------------

namespace {

// The ids of neurons that may start a link (R2: not an output) and end one
// (R1: not an input), in neurons() order.
void endpoints(const ann::RTNN& net, std::vector<int>& sources, std::vector<int>& targets) {
  sources.clear();
  targets.clear();
  for (const ann::Neuron& n : net.neurons()) {
    if (n.type != ann::NeuronType::Output) sources.push_back(n.id);
    if (n.type != ann::NeuronType::Input) targets.push_back(n.id);
  }
}

// Every (from, to) pair R1-R3 allow that has no link yet, in a fixed order.
std::vector<std::pair<int, int>> freePairs(const ann::RTNN& net) {
  std::vector<int> sources, targets;
  endpoints(net, sources, targets);
  std::vector<std::pair<int, int>> pairs;
  pairs.reserve(sources.size() * targets.size());
  for (int from : sources)
    for (int to : targets)
      if (!net.hasLink(from, to)) pairs.emplace_back(from, to);
  return pairs;
}

// Moves k elements chosen uniformly without replacement to the front of v
// (partial Fisher-Yates) and returns k (capped at v.size()).
template <class T>
std::size_t chooseFront(std::vector<T>& v, std::size_t k, annevo::Rng& rng) {
  k = std::min(k, v.size());
  for (std::size_t i = 0; i < k; ++i) std::swap(v[i], v[i + rng.index(v.size() - i)]);
  return k;
}

void notify(const GnarlObserver& observer, const GnarlEvent& e) {
  if (observer) observer(e);
}

}  // namespace

GnarlMutator::GnarlMutator(GnarlConfig config, std::size_t inputs, std::size_t outputs,
                           ann::Activation hiddenActivation, ann::Activation outputActivation)
    : config_(config),
      inputs_(inputs),
      outputs_(outputs),
      hiddenActivation_(hiddenActivation),
      outputActivation_(outputActivation) {}

std::size_t GnarlMutator::possibleLinks(const ann::RTNN& net) {
  const std::size_t h = net.hiddencount();
  return (net.incount() + h) * (net.outcount() + h);
}

ann::RTNN GnarlMutator::randomNet(annevo::Rng& rng) const {
  // Thesis 4.2.1: hidden count from [hmin, hmax], link count from
  // [lmin, lmax] (capped by the links R1-R3 allow), endpoints uniformly among
  // the allowed pairs (sampling without replacement keeps R3).
  ann::RTNN net(inputs_, outputs_, outputActivation_);
  const auto hidden = rng.uniformInt(config_.minHidden, config_.maxHidden);
  for (std::int64_t h = 0; h < hidden; ++h) net.addHiddenNeuron(hiddenActivation_);
  const auto wanted = static_cast<std::size_t>(rng.uniformInt(config_.minLinks, config_.maxLinks));
  std::vector<std::pair<int, int>> pairs = freePairs(net);
  const std::size_t links = chooseFront(pairs, wanted, rng);
  for (std::size_t i = 0; i < links; ++i) net.addLink(pairs[i].first, pairs[i].second, rng.uniform(-1.0, 1.0));
  return net;
}

double GnarlMutator::temperature(double fitness) const {
  const double t = 1.0 - fitness / config_.maxFitness;  // eq. 4.2
  return std::clamp(t, 0.0, 1.0);
}

std::size_t GnarlMutator::structuralCount(int dmin, int dmax, double tHat, annevo::Rng& rng) {
  assert(0 <= dmin && dmin <= dmax);
  // eq. 4.5: Dmin + floor(U(0,1) T^ (Dmax - Dmin)). U is drawn from [0, 1),
  // so (as with any continuous U) Dmax itself is reached with probability 0:
  // the counts are Dmin .. Dmax - 1 (docs/gnarl.md).
  const double extra = std::floor(rng.uniform() * tHat * static_cast<double>(dmax - dmin));
  return static_cast<std::size_t>(dmin) + static_cast<std::size_t>(extra);
}

std::size_t GnarlMutator::removeNeurons(ann::RTNN& net, std::size_t n, annevo::Rng& rng, std::size_t& removed,
                                        const GnarlObserver& observer) const {
  std::vector<int> hidden;
  for (const ann::Neuron& neuron : net.neurons())
    if (neuron.type == ann::NeuronType::Hidden) hidden.push_back(neuron.id);
  removed = chooseFront(hidden, n, rng);
  std::size_t links = 0;
  for (std::size_t i = 0; i < removed; ++i) {
    links += net.removeHiddenNeuron(hidden[i]);
    notify(observer, {GnarlOp::RemoveNeuron, hidden[i], -1, -1, 0.0});
  }
  return links;
}

std::size_t GnarlMutator::removeLinks(ann::RTNN& net, std::size_t n, annevo::Rng& rng,
                                      const GnarlObserver& observer) const {
  std::vector<std::pair<int, int>> links;
  links.reserve(net.linkcount());
  for (const ann::Link& l : net.links()) links.emplace_back(l.from, l.to);
  const std::size_t k = chooseFront(links, n, rng);
  for (std::size_t i = 0; i < k; ++i) {
    net.removeLink(links[i].first, links[i].second);
    notify(observer, {GnarlOp::RemoveLink, -1, links[i].first, links[i].second, 0.0});
  }
  return k;
}

std::size_t GnarlMutator::modifyWeights(ann::RTNN& net, double tHat, annevo::Rng& rng,
                                        const GnarlObserver& observer) const {
  // eq. 4.4: w = w + N(0, alpha T^) for every w, N(mu, sigma^2) written with
  // its variance as in the paper: the standard deviation is sqrt(alpha T^).
  const double sigma = std::sqrt(config_.alpha * tHat);
  if (sigma == 0.0) return 0;  // T^ = 0: the weights stay exactly as they are
  for (std::size_t i = 0; i < net.linkcount(); ++i) {
    const ann::Link& l = net.links()[i];
    const double w = l.weight + rng.normal(0.0, sigma);
    net.setLinkWeight(i, w);
    notify(observer, {GnarlOp::ModifyWeight, -1, l.from, l.to, w});
  }
  return net.linkcount();
}

std::size_t GnarlMutator::addLinks(ann::RTNN& net, std::size_t n, annevo::Rng& rng,
                                   const GnarlObserver& observer) const {
  // Thesis 5.3.2 addLink(): pairs of unconnected neurons, start and end may
  // be the same neuron, weight 0 so the network's function is unchanged.
  std::vector<std::pair<int, int>> pairs = freePairs(net);
  const std::size_t k = chooseFront(pairs, n, rng);
  for (std::size_t i = 0; i < k; ++i) {
    net.addLink(pairs[i].first, pairs[i].second, 0.0);
    notify(observer, {GnarlOp::AddLink, -1, pairs[i].first, pairs[i].second, 0.0});
  }
  return k;
}

std::size_t GnarlMutator::addNeurons(ann::RTNN& net, std::size_t n, const GnarlObserver& observer) const {
  for (std::size_t i = 0; i < n; ++i) {
    const int id = net.addHiddenNeuron(hiddenActivation_);
    notify(observer, {GnarlOp::AddNeuron, id, -1, -1, 0.0});
  }
  return n;
}

MutationReport GnarlMutator::mutate(ann::RTNN& net, double fitness, annevo::Rng& rng,
                                    const GnarlObserver& observer) const {
  MutationReport r;
  r.temperature = temperature(fitness);             // eq. 4.2
  r.instantaneous = rng.uniform() * r.temperature;  // eq. 4.3, one draw per mutation
  const double tHat = r.instantaneous;
  // One structural type: applied with probability LikelihoodParam, then
  // eq. 4.5 changes.
  auto planned = [&](int dmin, int dmax) -> std::size_t {
    const bool apply = rng.bernoulli(config_.likelihood);
    return apply ? structuralCount(dmin, dmax, tHat, rng) : 0;
  };

  // 1. Remove neurons (and their links) first, so nothing is added to a
  //    neuron about to go.
  r.plannedNeuronsRemove = planned(config_.minNeuronsRemove, config_.maxNeuronsRemove);
  r.linksRemovedWithNeurons = removeNeurons(net, r.plannedNeuronsRemove, rng, r.neuronsRemoved, observer);
  // 2. Remove links; the links that went with the neurons count against the
  //    planned number (thesis 5.3.2 removeLink()).
  r.plannedLinksRemove = planned(config_.minLinksRemove, config_.maxLinksRemove);
  if (r.plannedLinksRemove > r.linksRemovedWithNeurons)
    r.linksRemoved = removeLinks(net, r.plannedLinksRemove - r.linksRemovedWithNeurons, rng, observer);
  // 3. Parametric mutation of every remaining weight (eq. 4.4).
  r.weightsModified = modifyWeights(net, tHat, rng, observer);
  // 4. Add links (weight 0) — before adding neurons, so no new link touches a
  //    new neuron.
  r.plannedLinksAdd = planned(config_.minLinksAdd, config_.maxLinksAdd);
  r.linksAdded = addLinks(net, r.plannedLinksAdd, rng, observer);
  // 5. Add unconnected neurons.
  r.plannedNeuronsAdd = planned(config_.minNeuronsAdd, config_.maxNeuronsAdd);
  r.neuronsAdded = addNeurons(net, r.plannedNeuronsAdd, observer);
  return r;
}

// ---------------------------------------------------------------------------
// AbstractGnarl
// ---------------------------------------------------------------------------

AbstractGnarl::AbstractGnarl(Problem problem, CommonConfig common, GnarlConfig config, std::uint64_t seed)
    : AbstractEvolutionAlgorithm(problem, common, seed),
      mutator_(config, problem.inputs, problem.outputs, common.hiddenActivation, common.outputActivation) {
  // GnarlConfig::from checked both (a programmer's mistake otherwise).
  assert(common.populationSize >= 2);
  assert(config.minHidden <= config.maxHidden && config.minLinks <= config.maxLinks);
}

void AbstractGnarl::fillRandom() {
  pop_.clear();
  for (std::size_t i = 0; i < common().populationSize; ++i) pop_.push_back({randomNet(), std::nullopt});
}

bool AbstractGnarl::seedWith(const ann::RTNN& net) {
  if (pop_.empty() || net.incount() != problem().inputs || net.outcount() != problem().outputs) return false;
  pop_.front() = Member{net, std::nullopt};
  return true;
}

bool AbstractGnarl::doReceive(const ann::RTNN& net, double senderFitness, std::uint64_t /*age*/) {
  if (inbox_.size() >= common().populationSize) return false;
  inbox_.push_back({net, senderFitness});
  return true;
}

namespace {

void writeMember(annevo::StateWriter& out, const AbstractGnarl::Member& m) {
  ann::writeRtnn(out, m.net);
  state::writeOptional(out, m.fitness);
}

AbstractGnarl::Member readMember(annevo::StateReader& in, const Problem& problem) {
  AbstractGnarl::Member m{state::readNet(in, problem), std::nullopt};
  m.fitness = state::readOptional(in);
  return m;
}

}  // namespace

void AbstractGnarl::saveMembers(annevo::StateWriter& out) const {
  out.count(pop_.size());
  for (const Member& m : pop_) writeMember(out, m);
  out.count(inbox_.size());
  for (const Member& m : inbox_) writeMember(out, m);
}

void AbstractGnarl::loadMembers(annevo::StateReader& in) {
  std::deque<Member> pop;
  const std::size_t size = state::countOf(in, 16);
  for (std::size_t k = 0; k < size; ++k) pop.push_back(readMember(in, problem()));
  std::vector<Member> inbox;
  const std::size_t at = in.position();
  const std::size_t waiting = in.count(common().populationSize);
  for (std::size_t k = 0; k < waiting; ++k) inbox.push_back(readMember(in, problem()));
  for (const Member& m : inbox)
    if (!m.fitness) in.failAt(at, "received networks with their sender's fitness", "one without");
  pop_ = std::move(pop);
  inbox_ = std::move(inbox);
}

// ---------------------------------------------------------------------------
// GnarlClassic: generational selection (thesis 4.2.2; paper section IV)
// ---------------------------------------------------------------------------

void GnarlClassic::doInit() {
  fillRandom();
  inbox_.clear();
  pending_.clear();
}

std::vector<ann::RTNN> GnarlClassic::doAsk() {
  // The members that carry no fitness yet: all of the first generation, the
  // offspring of later ones (survivors keep the fitness of their evaluation).
  pending_.clear();
  std::vector<ann::RTNN> batch;
  for (std::size_t i = 0; i < pop_.size(); ++i)
    if (!pop_[i].fitness) {
      pending_.push_back(i);
      batch.push_back(pop_[i].net);
    }
  return batch;
}

bool GnarlClassic::doTell(std::span<const double> fitness) {
  assert(fitness.size() == pending_.size());
  for (std::size_t k = 0; k < pending_.size(); ++k) pop_[pending_[k]].fitness = fitness[k];
  pending_.clear();
  const std::size_t size = pop_.size();
  // 0. Received networks are candidate parents with their sender's fitness.
  for (Member& m : inbox_) pop_.push_back(std::move(m));
  inbox_.clear();

  // 1. Rank by fitness, best first. Ties go to the later member (offspring
  //    come after the survivors): an offspring as good as its parent replaces
  //    it, so neutral changes (e.g. a new zero-weight link) can drift instead
  //    of being discarded for ever (docs/gnarl.md).
  std::vector<std::size_t> order(pop_.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    if (*pop_[a].fitness != *pop_[b].fitness) return *pop_[a].fitness > *pop_[b].fitness;
    return a > b;
  });
  // 2. The best half (rounded up) of the generation's size are the parents
  //    and survive.
  const std::size_t parents = (size + 1) / 2;
  std::deque<Member> next;
  for (std::size_t r = 0; r < parents; ++r) next.push_back(std::move(pop_[order[r]]));
  // 3. The best parents make one mutated offspring each, filling the rest;
  //    the mutation's temperature is the parent's.
  for (std::size_t r = 0; r < size - parents; ++r) {
    Member child{next[r].net, std::nullopt};
    mutate(child.net, *next[r].fitness);
    next.push_back(std::move(child));
  }
  pop_ = std::move(next);
  return true;
}

void GnarlClassic::doSaveState(annevo::StateWriter& out) const {
  saveMembers(out);
  state::writeIndices(out, pending_);
}

void GnarlClassic::doLoadState(annevo::StateReader& in) {
  loadMembers(in);
  const std::size_t at = in.position();
  pending_ = state::readIndices(in, pop_.size(), "a population index");
  // The batch handed out is exactly the members without a fitness.
  const auto unrated =
      static_cast<std::size_t>(std::count_if(pop_.begin(), pop_.end(), [](const Member& m) { return !m.fitness; }));
  if (pending_.size() != handedOut().size() || (!handedOut().empty() && unrated != pending_.size()))
    in.failAt(at, "the " + std::to_string(handedOut().size()) + " members of the batch handed out",
              std::to_string(pending_.size()) + " indices for " + std::to_string(unrated) + " members without fitness");
  for (const std::size_t k : pending_)
    if (pop_[k].fitness) in.failAt(at, "members of the batch without fitness", "member " + std::to_string(k));
}

// ---------------------------------------------------------------------------
// GnarlIsland: selection after every evaluation (thesis 5.3.2)
// ---------------------------------------------------------------------------

namespace {

// The member with the lowest fitness (the first such from the front on ties);
// members not yet evaluated carry none and are never it.
std::optional<std::size_t> lowestFitness(const std::deque<AbstractGnarl::Member>& pop) {
  std::optional<std::size_t> worst;
  for (std::size_t i = 0; i < pop.size(); ++i)
    if (pop[i].fitness && (!worst || *pop[i].fitness < *pop[*worst].fitness)) worst = i;
  return worst;
}

}  // namespace

void GnarlIsland::doInit() {
  fillRandom();
  inbox_.clear();
  sinceGeneration_ = 0;
}

std::vector<ann::RTNN> GnarlIsland::doAsk() { return {pop_.front().net}; }

bool GnarlIsland::doTell(std::span<const double> fitness) {
  assert(fitness.size() == 1);
  const double f = fitness[0];
  Member evaluated = std::move(pop_.front());
  pop_.pop_front();
  const ann::RTNN original = evaluated.net;

  // 1. The evaluated network, mutated (KeepEvaluated: as it is), to the end;
  //    it carries the fitness of the evaluation it comes from.
  if (!keepEvaluated_) mutate(evaluated.net, f);
  pop_.push_back({std::move(evaluated.net), f});
  // 2. Delete the member with the lowest fitness (the first such from the
  //    front on ties); members not yet evaluated carry none and are spared.
  if (const std::optional<std::size_t> worst = lowestFitness(pop_))
    pop_.erase(pop_.begin() + static_cast<std::ptrdiff_t>(*worst));
  // 3. A mutated clone of the evaluated network to the end, same fitness.
  ann::RTNN clone = original;
  mutate(clone, f);
  pop_.push_back({std::move(clone), f});
  // 4. Migrants: each replaces the member with the lowest fitness and is
  //    evaluated next.
  for (Member& migrant : inbox_) {
    if (const std::optional<std::size_t> worst = lowestFitness(pop_))
      pop_.erase(pop_.begin() + static_cast<std::ptrdiff_t>(*worst));
    else
      pop_.pop_back();  // nobody evaluated yet: the last in the queue
    pop_.push_front(std::move(migrant));
  }
  inbox_.clear();

  if (++sinceGeneration_ < common().populationSize) return false;
  sinceGeneration_ = 0;
  return true;
}

void GnarlIsland::doSaveState(annevo::StateWriter& out) const {
  saveMembers(out);
  out.u64(sinceGeneration_);
}

void GnarlIsland::doLoadState(annevo::StateReader& in) {
  loadMembers(in);
  if (pop_.empty() || handedOut().size() > 1)
    in.fail("a population and at most one network handed out",
            std::to_string(pop_.size()) + " members and " + std::to_string(handedOut().size()) + " handed out");
  sinceGeneration_ = state::readIndex(in, common().populationSize, "the evaluations into the generation");
}

// ---------------------------------------------------------------------------
// Registration (include/evo/factory.h)
// ---------------------------------------------------------------------------

namespace {

template <class Algorithm>
AlgorithmInfo gnarlInfo(std::string name, std::string description) {
  AlgorithmInfo info;
  info.name = name;
  info.description = std::move(description);
  info.params = GnarlConfig::specs();
  constexpr bool island = std::is_same_v<Algorithm, GnarlIsland>;
  if constexpr (island)
    info.params.push_back(ParamSpec::boolean(
        "KeepEvaluated", false,
        "the evaluated network itself, not a mutant, goes back to the end of the population (elitist reading of "
        "thesis 5.3.2; docs/gnarl.md)"));
  info.configure = [name](const Problem& problem, const ParamSet& params) -> AlgorithmMaker {
    const CommonConfig common = CommonConfig::from(params);
    const GnarlConfig config = GnarlConfig::from(params, problem, "algorithm " + name);
    if constexpr (island) {
      const bool keepEvaluated = params.getBool("KeepEvaluated");
      return
          [=](std::uint64_t seed) { return std::make_unique<Algorithm>(problem, common, config, seed, keepEvaluated); };
    } else {
      return [=](std::uint64_t seed) { return std::make_unique<Algorithm>(problem, common, config, seed); };
    }
  };
  return info;
}

}  // namespace

AlgorithmInfo gnarlClassicInfo() {
  return gnarlInfo<GnarlClassic>("gnarl-classic",
                                 "GNARL (Angeline et al. 1994): best half survive, each makes one mutated offspring");
}

AlgorithmInfo gnarlIslandInfo() {
  return gnarlInfo<GnarlIsland>("gnarl-island",
                                "GNARL with selection after every evaluation (thesis 5.3.2 GnarlIsland)");
}

}  // namespace evo
