// controllers::RobotController and AnnDriverController (thesis 5.3.3); the
// evaluation cycle is described in include/controllers/robot_controller.h.
#include "controllers/robot_controller.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <numeric>
#include <set>

#include "ann/nn_io.h"
#include "evo/factory.h"

namespace fs = std::filesystem;

namespace controllers {

namespace {

// Shortest text that reads back to the same double (deterministic logs).
std::string num(double v) {
  char buf[64];
  auto [p, ec] = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, p);
}

const std::set<std::string>& controllerKeys() {
  static const std::set<std::string> keys = {
      "algorithm", "ticksPerDriver", "stopEvolutionFitness", "stopEvolutionGeneration", "reevaluate",
      "resetBetweenEvaluations", "stopSimulationWhenDone", "evolve", "network", "fitness", "proximitySensor",
      "seed", "output", "savePng"};
  return keys;
}

ann::RTNN loadNetwork(const std::string& path, std::size_t inputs, const ParamErrorFn& error) {
  ann::RTNN net;
  try {
    net = ann::NNInput::readFromFile(path);
  } catch (const annevo::UserError& e) {
    throw error("network", "a readable .dot network (" + e.message() + ")", path);
  }
  if (net.incount() != inputs || net.outcount() != DriverConfig::kOutputs)
    throw error("network",
                "a network with " + std::to_string(inputs) + " inputs and 2 outputs (the driver's map), it has " +
                    std::to_string(net.incount()) + " and " + std::to_string(net.outcount()),
                path);
  return net;
}

}  // namespace

std::string RobotController::resolvePath(const std::string& path) const {
  if (path.empty() || fs::path(path).is_absolute()) return path;
  const fs::path dir = fs::path(binding().scenarioFile).parent_path();
  return (dir / path).lexically_normal().string();
}

void RobotController::initialize() {
  const ParamErrorFn error = [this](const std::string& k, const std::string& e, const std::string& g) {
    return paramError(k, e, g);
  };
  RobotControllerConfig& c = config_;

  // Controller parameters.
  c.algorithm = paramString("algorithm", c.algorithm);
  const evo::AlgorithmInfo* info = nullptr;
  try {
    info = &evo::EvolutionAlgorithmFactory::info(c.algorithm);
  } catch (const annevo::UserError& e) {
    throw paramError("algorithm", "a registered algorithm (" + e.message() + ")", c.algorithm);
  }
  c.ticksPerDriver = paramInt("ticksPerDriver", c.ticksPerDriver);
  if (c.ticksPerDriver < 1) throw paramError("ticksPerDriver", "an integer >= 1", paramString("ticksPerDriver", ""));
  c.stopEvolutionFitness = paramDouble("stopEvolutionFitness", c.stopEvolutionFitness);
  c.stopEvolutionGeneration = paramInt("stopEvolutionGeneration", c.stopEvolutionGeneration);
  if (c.stopEvolutionGeneration < 0)
    throw paramError("stopEvolutionGeneration", "an integer >= 0 (0 = no limit)", paramString("stopEvolutionGeneration", ""));
  c.reevaluate = paramInt("reevaluate", c.reevaluate);
  if (c.reevaluate < 0) throw paramError("reevaluate", "an integer >= 0", paramString("reevaluate", ""));
  auto flag = [&](const std::string& key, bool def) {
    if (!hasParam(key)) return def;
    auto b = paramtext::boolean(paramString(key, ""));
    if (!b) throw paramError(key, "true or false", paramString(key, ""));
    return *b;
  };
  c.resetBetweenEvaluations = flag("resetBetweenEvaluations", c.resetBetweenEvaluations);
  c.stopSimulationWhenDone = flag("stopSimulationWhenDone", c.stopSimulationWhenDone);
  c.evolve = flag("evolve", c.evolve);
  c.savePng = flag("savePng", c.savePng);
  c.network = resolvePath(paramString("network", ""));
  c.fitness = paramString("fitness", c.fitness);
  c.proximitySensor = paramString("proximitySensor", c.proximitySensor);
  if (hasParam("seed")) {
    const long long s = paramInt("seed", 0);
    if (s < 0) throw paramError("seed", "a non-negative integer", paramString("seed", ""));
    c.seed = static_cast<std::uint64_t>(s);
  } else {
    c.seed = binding().seed;
  }
  c.output = hasParam("output") ? resolvePath(paramString("output", ""))
                                : (outputDir().empty() ? std::string() : outputDir() + "/" + controllerName());
  if (!c.evolve && c.network.empty())
    throw paramError("network", "a .dot file to drive with when evolve=false", "");

  // Everything else: fitness settings, driver parameters, or the algorithm's
  // own parameters; anything else is a mistake.
  std::set<std::string> declared;
  for (const evo::ParamSpec& s : info->params) declared.insert(s.name);
  sim::ParamMap driverParams;
  for (const auto& [key, value] : params()) {
    if (controllerKeys().count(key)) continue;
    if (key.rfind("fitness.", 0) == 0) {
      c.fitnessSettings[key.substr(8)] = value;
    } else if (DriverConfig::isDriverParam(key)) {
      driverParams[key] = value;
    } else if (declared.count(key)) {
      c.algorithmParams[key] = value;
    } else {
      std::string list;
      for (const auto& n : declared) list += (list.empty() ? "" : ", ") + n;
      throw paramError(key, "a RobotController parameter (docs/plugin.md) or a parameter of algorithm '" +
                                c.algorithm + "' (" + list + ")",
                       value);
    }
  }

  // The driver and the fitness function.
  driver_ = std::make_unique<AnnDriver>(DriverConfig::fromParams(driverParams, robot(), error));
  const FitnessRegistry* registry = FitnessRegistry::of(gameManager());
  if (!registry)
    throw annevo::UserError("controller '" + controllerName() + "': no fitness registry in this world (libann.so not started)",
                            binding().scenarioFile, binding().line);
  try {
    fitness_ = registry->make(c.fitness, c.fitnessSettings);
  } catch (const annevo::UserError& e) {
    throw paramError("fitness", "a fitness function with valid settings (" + e.message() + ")", c.fitness);
  }
  const sim::Sensor* prox = sensor(c.proximitySensor);
  if (!prox) throw paramError("proximitySensor", "a sensor of robot '" + robotName() + "'", c.proximitySensor);

  // Logs.
  if (!c.output.empty()) {
    std::error_code ec;
    fs::create_directories(c.output, ec);
    evalLog_.open(c.output + "/evaluations.csv");
    genLog_.open(c.output + "/generations.csv");
    if (ec || !evalLog_ || !genLog_) throw paramError("output", "a writable folder", c.output);
    evalLog_ << "robot,evaluation,generation,phase,fitness,neurons,links,time\n";
    genLog_ << "robot,generation,evaluations,best,mean,median,bestSoFar,time\n";
  }

  // The first network.
  if (!c.evolve) {
    phase_ = Phase::Watching;
    startEvaluation(loadNetwork(c.network, driver_->inputCount(), error));
    return;
  }
  evo::ParamMap algoParams = c.algorithmParams;
  // Online defaults (docs/plugin.md): small populations, bounded activations,
  // GNARL's fmax from the fitness function when it is bounded.
  if (declared.count("PopulationSize") && !algoParams.count("PopulationSize")) algoParams["PopulationSize"] = "20";
  if (declared.count("OutputActivation") && !algoParams.count("OutputActivation")) algoParams["OutputActivation"] = "tanh";
  if (declared.count("HiddenActivation") && !algoParams.count("HiddenActivation")) algoParams["HiddenActivation"] = "tanh";
  if (declared.count("MaxFitness") && !algoParams.count("MaxFitness") && std::isfinite(fitness_->maxScore()))
    algoParams["MaxFitness"] = num(fitness_->maxScore());
  evo::Problem problem{driver_->inputCount(), DriverConfig::kOutputs, fitness_->maxScore()};
  try {
    algorithm_ = evo::EvolutionAlgorithmFactory::getEvolutionAlgorithm(c.algorithm, algoParams, problem, c.seed);
  } catch (const annevo::UserError& e) {
    throw annevo::UserError("controller '" + controllerName() + "': " + e.message(), binding().scenarioFile,
                            binding().line);
  }
  if (!c.network.empty()) {
    const ann::RTNN seedNet = loadNetwork(c.network, driver_->inputCount(), error);
    if (!algorithm_->seedWith(seedNet))
      throw paramError("network", "an algorithm that accepts an initial network (gnarl-classic, gnarl-island, random-search)",
                       c.algorithm);
  }
  phase_ = Phase::Evolving;
  startEvaluation(algorithm_->nextRtnn(0.0));
}

void RobotController::startEvaluation(const ann::RTNN& net) {
  driver_->setNetwork(net);
  fitness_->reset();
  ticksDone_ = 0;
}

void RobotController::ProcessMessage(const sim::Message& message) {
  switch (message.type) {
    case sim::MessageType::Tick:
      tick();
      break;
    case sim::MessageType::Stop:
      saveBest();
      evalLog_.flush();
      genLog_.flush();
      break;
    default:
      break;
  }
}

void RobotController::tick() {
  const auto [left, right] = driver_->tick(robot());
  if (phase_ == Phase::Done) return;
  // What the robot itself sensed and did this tick (online fitness).
  const sim::Sensor* prox = sensor(config_.proximitySensor);
  proximity_.clear();
  for (double v : prox->values()) proximity_.push_back(v / 4095.0);
  FitnessInput in;
  in.proximity = proximity_;
  const double max = robot().maxWheelSpeed();
  in.left = max > 0 ? left / max : 0.0;
  in.right = max > 0 ? right / max : 0.0;
  in.foodFound = pendingFood_;
  foodTotal_ += pendingFood_;
  pendingFood_ = 0;
  fitness_->update(in);
  if (++ticksDone_ >= config_.ticksPerDriver) endEvaluation();
}

void RobotController::endEvaluation() {
  const double f = fitness_->score();
  const ann::RTNN evaluated = driver_->network();
  ++evaluation_;
  if (config_.resetBetweenEvaluations) {
    // Back to the start pose, at rest until the next evaluation's first tick.
    resetPose();
    setWheelSpeeds(0.0, 0.0);
  }

  if (phase_ == Phase::Watching) {
    logEvaluation(f, "watch", 0, evaluated);
    reevalScores_.push_back(f);
    if (config_.reevaluate > 0 && static_cast<long long>(reevalScores_.size()) >= config_.reevaluate) {
      phase_ = Phase::Done;
      if (config_.stopSimulationWhenDone) gameManager().requestStop();
    }
    startEvaluation(evaluated);
    if (phase_ == Phase::Done) driver_->setNetwork(evaluated);
    return;
  }

  if (phase_ == Phase::Reevaluating) {
    logEvaluation(f, "reevaluation", algorithm_->generation(), evaluated);
    reevalScores_.push_back(f);
    if (static_cast<long long>(reevalScores_.size()) >= config_.reevaluate) {
      phase_ = Phase::Done;
      if (config_.stopSimulationWhenDone) gameManager().requestStop();
    }
    startEvaluation(*bestNet_);
    return;
  }

  // Evolving: log, report to the algorithm (thesis nextRtnn), keep the best.
  const std::size_t generation = algorithm_->generation();
  logEvaluation(f, "evolution", generation, evaluated);
  generationScores_.push_back(f);
  if (!bestNet_ || f > bestFitness_) {
    bestFitness_ = f;
    bestNet_ = evaluated;
    bestSaved_ = false;
  }
  const ann::RTNN& next = algorithm_->nextRtnn(f);
  if (algorithm_->generation() != lastGeneration_) {
    logGeneration(lastGeneration_);
    lastGeneration_ = algorithm_->generation();
    saveBest();
  }
  const bool reached = f >= config_.stopEvolutionFitness;
  const bool exhausted = config_.stopEvolutionGeneration > 0 &&
                         static_cast<long long>(algorithm_->generation()) >= config_.stopEvolutionGeneration;
  if (reached || exhausted) {
    saveBest();
    if (config_.reevaluate > 0) {
      phase_ = Phase::Reevaluating;
    } else {
      phase_ = Phase::Done;
      if (config_.stopSimulationWhenDone) gameManager().requestStop();
    }
    startEvaluation(*bestNet_);
    return;
  }
  startEvaluation(next);
}

void RobotController::logEvaluation(double fitness, const char* phase, std::size_t generation, const ann::RTNN& net) {
  if (!evalLog_.is_open()) return;
  evalLog_ << robotName() << ',' << evaluation_ << ',' << generation << ',' << phase << ',' << num(fitness) << ','
           << net.neuroncount() << ',' << net.linkcount() << ',' << num(endTime()) << '\n';
  evalLog_.flush();  // a run may end at any evaluation (requestStop)
}

void RobotController::logGeneration(std::size_t generation) {
  if (generationScores_.empty()) return;
  std::vector<double> s = generationScores_;
  generationScores_.clear();
  std::sort(s.begin(), s.end());
  const double mean = std::accumulate(s.begin(), s.end(), 0.0) / static_cast<double>(s.size());
  const std::size_t n = s.size();
  const double median = n % 2 ? s[n / 2] : (s[n / 2 - 1] + s[n / 2]) / 2.0;
  if (!genLog_.is_open()) return;
  genLog_ << robotName() << ',' << generation << ',' << evaluation_ << ',' << num(s.back()) << ',' << num(mean) << ','
          << num(median) << ',' << num(bestFitness_) << ',' << num(endTime()) << '\n';
  genLog_.flush();
  evalLog_.flush();
}

double RobotController::endTime() const {
  // Called while the evaluation's last tick is processed: that tick ends one step later.
  return static_cast<double>(gameManager().tick() + 1) * gameManager().timeStep();
}

void RobotController::saveBest() {
  if (bestSaved_ || !bestNet_ || config_.output.empty()) return;
  // Atomic writes (temporary file, then rename) by NNOutput.
  const ann::NeuronNames names = driver_->config().neuronNames();
  ann::NNOutput::outputToFile(*bestNet_, config_.output + "/best.dot", "dot", false, names);
  if (config_.savePng) ann::NNOutput::outputToFile(*bestNet_, config_.output + "/best.png", "png", false, names);
  bestSaved_ = true;
}

void AnnDriverController::initialize() {
  const ParamErrorFn error = [this](const std::string& k, const std::string& e, const std::string& g) {
    return paramError(k, e, g);
  };
  sim::ParamMap driverParams;
  for (const auto& [key, value] : params()) {
    if (key == "network") continue;
    if (!DriverConfig::isDriverParam(key))
      throw paramError(
          key, "network or a driver parameter (inputs, input.*, output.*, food.*, netStepsPerTick, inputTiming)",
          value);
    driverParams[key] = value;
  }
  driver_ = std::make_unique<AnnDriver>(DriverConfig::fromParams(driverParams, robot(), error));
  std::string path = paramString("network", "");
  if (path.empty()) throw paramError("network", "a .dot file", "");
  if (!fs::path(path).is_absolute())
    path = (fs::path(binding().scenarioFile).parent_path() / path).lexically_normal().string();
  driver_->setNetwork(loadNetwork(path, driver_->inputCount(), error));
}

void AnnDriverController::ProcessMessage(const sim::Message& message) {
  if (message.type == sim::MessageType::Tick) driver_->tick(robot());
}

}  // namespace controllers
