// RobotController and AnnDriverController in checkpoints (docs/checkpoints.md):
// what robot_controller.cpp keeps from one tick to the next, written in one
// fixed order and read back into a controller that initialize() built afresh
// from the same scenario.
#include "ann/rtnn_state.h"
#include "annevo/state_io.h"
#include "controllers/robot_controller.h"

namespace controllers {

namespace {

// Where current_ points.
enum class Current : std::uint64_t { Algorithm = 0, Watched = 1, Best = 2 };

void writeScores(annevo::StateWriter& out, const std::vector<double>& scores) {
  out.count(scores.size());
  for (double s : scores) out.f64(s);
}

std::vector<double> readScores(annevo::StateReader& in) {
  std::vector<double> scores(in.count(in.remaining() / 8));
  for (double& s : scores) s = in.f64();
  return scores;
}

void writeNet(annevo::StateWriter& out, const std::optional<ann::RTNN>& net) {
  out.boolean(net.has_value());
  if (net) ann::writeRtnn(out, *net);
}

std::optional<ann::RTNN> readNet(annevo::StateReader& in) {
  if (!in.boolean()) return std::nullopt;
  return ann::readRtnn(in);
}

// A log's length, or none when it is not open.
void writeLog(annevo::StateWriter& out, annevo::StreamedOutput* log) {
  out.boolean(log && log->isOpen());
  if (log && log->isOpen()) out.u64(log->size());
}

void readLog(annevo::StateReader& in, annevo::StreamedOutput* log, const std::string& what) {
  const std::size_t at = in.position();
  const bool open = in.boolean();
  if (open != (log && log->isOpen()))
    in.failAt(at, what + (log && log->isOpen() ? " open (the scenario's)" : " closed (the scenario's)"),
              open ? "open" : "closed");
  if (open) log->truncate(in.u64());
}

}  // namespace

void RobotController::saveState(annevo::StateWriter& out) const {
  if (phase_ == Phase::Offline || phase_ == Phase::Evaluating)
    throw annevo::UserError("controller '" + controllerName() +
                            "' evolves offline (mode=offline), which is not checkpointed (docs/checkpoints.md); "
                            "expected --checkpoint-every 0");
  // Buffered rows reach the files first: the lengths saved below are on disk.
  evalLog_.flush();
  genLog_.flush();
  out.tag("robot-controller");
  out.u64(static_cast<std::uint64_t>(phase_));
  out.i64(ticksDone_);
  out.i64(evaluation_);
  out.i64(pendingFood_);
  out.i64(foodTotal_);
  const Current current = watched_ && current_ == &*watched_ ? Current::Watched
                          : bestNet_ && current_ == &*bestNet_ ? Current::Best
                                                               : Current::Algorithm;
  out.u64(static_cast<std::uint64_t>(current));
  if (current == Current::Algorithm) ann::writeRtnn(out, *current_);
  writeNet(out, bestNet_);
  out.f64(bestFitness_);
  driver_->saveState(out);
  fitness_->saveState(out);
  writeScores(out, generationScores_);
  out.u64(lastGeneration_);
  out.boolean(bestSaved_);
  out.boolean(pngWarned_);
  writeScores(out, reevalScores_);
  writeLog(out, &evalLog_);
  writeLog(out, &genLog_);
  out.boolean(algorithm_ != nullptr);
  if (algorithm_) algorithm_->saveState(out);
  if (!config_.exchange) return;
  out.tag("exchange");
  out.i64(sinceBroadcast_);
  out.count(chunks_.size());
  for (const auto& c : chunks_) out.str(std::string_view(reinterpret_cast<const char*>(c.data()), c.size()));
  out.u64(nextChunk_);
  out.boolean(idleSet_);
  out.u64(sequence_);
  out.boolean(lastFitness_.has_value());
  if (lastFitness_) out.f64(*lastFitness_);
  writeNet(out, lastEvaluated_);
  reassembler_.saveState(out);
  writeLog(out, migrations_.get());
}

void RobotController::loadState(annevo::StateReader& in) {
  in.tag("robot-controller");
  std::size_t at = in.position();
  const std::uint64_t phase = in.u64();
  if (phase > static_cast<std::uint64_t>(Phase::Watching) || (phase == static_cast<std::uint64_t>(Phase::Watching)) !=
                                                                   (phase_ == Phase::Watching))
    in.failAt(at, "a phase of controller '" + controllerName() + "' (evolve=" + (config_.evolve ? "true" : "false") + ")",
              std::to_string(phase));
  phase_ = static_cast<Phase>(phase);
  ticksDone_ = in.i64();
  evaluation_ = in.i64();
  pendingFood_ = static_cast<int>(in.i64());
  foodTotal_ = in.i64();
  at = in.position();
  const std::uint64_t current = in.u64();
  if (current == static_cast<std::uint64_t>(Current::Algorithm)) {
    resumed_ = ann::readRtnn(in);
    if (resumed_->incount() != driver_->inputCount() || resumed_->outcount() != DriverConfig::kOutputs)
      in.failAt(at, "a network with the driver's " + std::to_string(driver_->inputCount()) + " inputs and 2 outputs",
                std::to_string(resumed_->incount()) + " inputs");
  } else if (current > static_cast<std::uint64_t>(Current::Best)) {
    in.failAt(at, "0 (the algorithm's network), 1 (the watched one) or 2 (the best)", std::to_string(current));
  }
  bestNet_ = readNet(in);
  bestFitness_ = in.f64();
  if (current == static_cast<std::uint64_t>(Current::Watched) && !watched_)
    in.failAt(at, "a network under evaluation of this controller", "the watched network of evolve=false");
  if (current == static_cast<std::uint64_t>(Current::Best) && !bestNet_)
    in.failAt(at, "a network under evaluation of this controller", "a best network, and none is saved");
  current_ = current == static_cast<std::uint64_t>(Current::Watched) ? &*watched_
             : current == static_cast<std::uint64_t>(Current::Best)  ? &*bestNet_
                                                                     : &*resumed_;
  driver_->setNetwork(*current_);
  driver_->loadState(in);
  fitness_->loadState(in);
  generationScores_ = readScores(in);
  lastGeneration_ = in.u64();
  bestSaved_ = in.boolean();
  pngWarned_ = in.boolean();
  reevalScores_ = readScores(in);
  readLog(in, &evalLog_, "the evaluation log");
  readLog(in, &genLog_, "the generation log");
  at = in.position();
  if (in.boolean() != (algorithm_ != nullptr))
    in.failAt(at, algorithm_ ? "the state of algorithm " + config_.algorithm : "no algorithm (evolve=false)",
              algorithm_ ? "none" : "an algorithm's state");
  if (algorithm_) algorithm_->loadState(in);
  if (!config_.exchange) return;
  in.tag("exchange");
  sinceBroadcast_ = in.i64();
  chunks_.assign(in.count(255), {});
  for (auto& c : chunks_) {
    at = in.position();
    const std::string bytes = in.str();
    if (bytes.size() > payloadBytes_)
      in.failAt(at, "a chunk of at most " + std::to_string(payloadBytes_) + " bytes", std::to_string(bytes.size()));
    c.assign(bytes.begin(), bytes.end());
  }
  at = in.position();
  nextChunk_ = in.u64();
  if (nextChunk_ > chunks_.size())
    in.failAt(at, "a chunk index up to " + std::to_string(chunks_.size()), std::to_string(nextChunk_));
  idleSet_ = in.boolean();
  at = in.position();
  const std::uint64_t sequence = in.u64();
  if (sequence > 255) in.failAt(at, "a sequence number (0-255)", std::to_string(sequence));
  sequence_ = static_cast<std::uint8_t>(sequence);
  lastFitness_.reset();
  if (in.boolean()) lastFitness_ = in.f64();
  lastEvaluated_ = readNet(in);
  reassembler_.loadState(in);
  readLog(in, migrations_.get(), "the migration log");
}

}  // namespace controllers
