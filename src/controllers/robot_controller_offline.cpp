// RobotController with mode=offline (include/sim/offline.h, docs/plugin.md
// "Offline evolution"): the host world runs the algorithm through its batch
// interface (ask/tell), evaluation worlds drive one network each.
#include <cmath>
#include <stdexcept>

#include "ann/nn_io.h"
#include "annevo/number_text.h"
#include "annevo/rng.h"
#include "controllers/robot_controller.h"

namespace controllers {

std::uint64_t RobotController::evaluationTicks() const {
  return static_cast<std::uint64_t>(std::llround(config_.evaluationTime / gameManager().timeStep()));
}

void RobotController::begin() {
  if (!config_.offline || !algorithmParams_) throw std::logic_error("RobotController::begin: not an offline host");
  openLogs();
  makeAlgorithm(std::move(*algorithmParams_));
  algorithmParams_.reset();
  phase_ = Phase::Evolving;
}

std::vector<sim::OfflineEvolution::Evaluation> RobotController::nextBatch() {
  if (!batch_.empty()) throw std::logic_error("RobotController::nextBatch: the last batch was not told");
  if (phase_ == Phase::Evolving)
    batch_ = algorithm_->ask();
  else if (phase_ == Phase::Reevaluating)
    batch_.assign(static_cast<std::size_t>(config_.reevaluate), *bestNet_);
  else
    return {};
  // The worlds of one batch: `evaluations` seeds, the same for every network
  // of the batch (derived from the controller's seed and the batch number).
  std::vector<Evaluation> out;
  const std::uint64_t batch = batches_++;
  const auto k = static_cast<std::uint64_t>(config_.evaluations);
  for (std::size_t i = 0; i < batch_.size(); ++i) {
    const std::string text = ann::NNOutput::toDot(batch_[i]);
    // Re-evaluations of the best: every one in worlds of its own.
    const std::uint64_t first = phase_ == Phase::Reevaluating ? i * k : 0;
    for (std::uint64_t j = 0; j < k; ++j)
      out.push_back(Evaluation{text, annevo::deriveSeed(binding().seed, {batch, first + j})});
  }
  return out;
}

void RobotController::tell(std::span<const double> scores) {
  const auto k = static_cast<std::size_t>(config_.evaluations);
  if (batch_.empty() || scores.size() != batch_.size() * k)
    throw std::logic_error("RobotController::tell: " + std::to_string(scores.size()) + " scores for " +
                           std::to_string(batch_.size()) + " networks of " + std::to_string(k) + " worlds");
  std::vector<double> means(batch_.size());
  bool reached = false;
  for (std::size_t i = 0; i < batch_.size(); ++i) {
    double sum = 0.0;
    for (std::size_t j = 0; j < k; ++j) sum += scores[i * k + j];
    means[i] = sum / static_cast<double>(k);
    ++evaluation_;
    offlineTime_ += static_cast<double>(k * evaluationTicks()) * gameManager().timeStep();
    if (phase_ == Phase::Reevaluating) {
      logEvaluation(means[i], "reevaluation", algorithm_->generation(), batch_[i]);
      reevalScores_.push_back(means[i]);
    } else {
      noteEvaluation(means[i], batch_[i]);
      reached = reached || means[i] >= config_.stopEvolutionFitness;
    }
  }
  if (phase_ == Phase::Reevaluating) {
    batch_.clear();
    phase_ = Phase::Done;
    return;
  }
  algorithm_->tell(means);
  batch_.clear();
  if (algorithm_->generation() != lastGeneration_) {
    logGeneration(lastGeneration_);
    lastGeneration_ = algorithm_->generation();
    saveBest();
  }
  const bool exhausted = static_cast<long long>(algorithm_->generation()) >= config_.stopEvolutionGeneration;
  if (reached || exhausted) {
    saveBest();
    phase_ = config_.reevaluate > 0 ? Phase::Reevaluating : Phase::Done;
  }
}

void RobotController::evaluate(const std::string& network) {
  if (phase_ != Phase::Offline) throw std::logic_error("RobotController::evaluate: not a fresh evaluation world");
  watched_ = ann::NNInput::readFromString(network, "the network to evaluate");
  if (watched_->incount() != driver_->inputCount() || watched_->outcount() != DriverConfig::kOutputs)
    throw std::logic_error("RobotController::evaluate: a network of another shape");
  phase_ = Phase::Evaluating;
  startEvaluation(&*watched_);
}

}  // namespace controllers
