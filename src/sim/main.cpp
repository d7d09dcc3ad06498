// swarmsim — the simulator host command (issue 7; thesis 5.2: the Delta3D
// executable that loads the simulation, which loads the plugins).
//
//   swarmsim SCENARIO.xml [--seconds T | --steps N] [--seed S] [--output DIR]
//            [--trace FILE.csv] [--scene-every K] [--gui] [--screenshot FILE]
//            [--screenshot-every K DIR] [--rays] [--quiet] [--ros [--ros-timeout S]]
//            [--plugin-path DIR]... [--allow-plugin FILE]...
//   swarmsim SCENARIO.xml ... [--checkpoint-every S]
//   swarmsim --resume DIR [--force]
//   swarmsim SCENARIO.xml --seeds 1-30 --output DIR [--workers N] [...]
//   swarmsim OFFLINE.xml [--workers N] [--seed S] [--output DIR]
//
// --seeds runs every seed into DIR/seed-K/, N at once, or over the ranks of
// an MPI job under mpirun (seeds.h; docs/swarmsim.md, "Many seeds"). A
// scenario with a controller in mode=offline evolves offline, its
// evaluations on N worker processes or over the ranks of an MPI job
// (offline.h; docs/swarmsim.md, "Offline evolution").
//
// Plugins load only from trusted folders or as allowed files (docs/plugin.md,
// "Trust"); each loaded one is logged with its SHA-256. OUTPUT/manifest.json
// records the run (docs/swarmsim.md, "The run manifest"). SIGINT/SIGTERM end
// the run after the current tick: outputs are completed, the manifest says
// "interrupted", the exit code is 128 + the signal.
//
// Checkpoints (docs/checkpoints.md): every --checkpoint-every simulated
// seconds (default 60) the state goes to OUTPUT/checkpoint.bin and the world
// is rebuilt from it, exactly as --resume DIR rebuilds it, so a run killed
// at any moment and resumed writes the same bytes as one never killed.
//
// --ros (when built with ROS 1): the robots marked external="true" are run by
// controllers outside, through ROS topics at simulated time (ros_bridge.h).
//
// Exit codes: 0 success, 2 a user mistake (scenario, flag; message names
// file:line), 3 an internal error.
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <limits>
#include <optional>
#include <sstream>
#include <thread>

#include "annevo/csv.h"
#include "annevo/error.h"
#include "annevo/files.h"
#include "annevo/number_text.h"
#include "annevo/params.h"
#include "annevo/state_io.h"
#include "checkpoint.h"
#include "cli.h"
#include "distributed/cluster.h"
#include "distributed/dispatch.h"
#include "manifest.h"
#include "offline.h"
#include "plugin_loader.h"
#include "progress.h"
#include "scene_recorder.h"
#include "seeds.h"
#include "sim/controller.h"
#include "simulation.h"
#ifdef SWARMSIM_HAVE_RENDER
#include "render.h"
#endif
#ifdef SWARMSIM_HAVE_ROS
#include <ros/init.h>

#include "ros_bridge.h"
#endif

namespace fs = std::filesystem;

namespace {

constexpr double kMaxSeconds = 1e9;            // s: about 32 years of simulated time
constexpr long long kMaxSteps = 100000000000;  // ticks
constexpr double kDefaultCheckpointEvery = 60;  // simulated s

// K of --screenshot-every K DIR.
annevo::ParamSpec screenshotEverySpec() {
  return annevo::ParamSpec::integer("K", 1, 1, kMaxSteps, "a picture every K ticks");
}

struct Options {
  std::string scenario;
  std::optional<double> seconds;
  std::optional<long long> steps;
  std::optional<std::uint64_t> seed;
  std::string output, trace, screenshot;
  std::vector<std::string> screenshotEvery;
  std::uint64_t sceneEvery = 0;
  bool gui = false, quiet = false, rays = false;
  bool force = false;  // --force: write into a non-empty --output folder; resume despite differences
  std::optional<double> checkpointEvery;  // --checkpoint-every, when given
  std::string resume;                     // --resume DIR: the run folder (absolute)
  annevo::cli::ProgressMode progress = annevo::cli::ProgressMode::Auto;
  bool ros = false;
  double rosTimeout = 10;
  unsigned workers = 1;          // --workers: seeds at once, or offline evaluation processes
  sim::PluginTrust pluginTrust;  // --plugin-path, --allow-plugin
  int argc = 0;
  const char* const* argv = nullptr;
};

volatile std::sig_atomic_t interruptSignal = 0;
extern "C" void onInterrupt(int signal) { interruptSignal = signal; }

// The evolving robots' part of the progress line: how many evolve, their
// completed generations (the least and the most), evaluations made, the
// swarm's best fitness so far and the robots' mean last fitness.
std::string evolutionProgress(const std::vector<sim::ControllerComponentBase*>& controllers) {
  std::size_t robots = 0, lastCount = 0;
  std::uint64_t evaluations = 0, genMin = std::numeric_limits<std::uint64_t>::max(), genMax = 0;
  std::optional<double> best;
  double lastSum = 0;
  for (const sim::ControllerComponentBase* c : controllers) {
    const auto s = c->evolutionStatus();
    if (!s) continue;
    ++robots;
    evaluations += s->evaluations;
    genMin = std::min(genMin, s->generation);
    genMax = std::max(genMax, s->generation);
    if (s->best && (!best || *s->best > *best)) best = s->best;
    if (s->last) {
      lastSum += *s->last;
      ++lastCount;
    }
  }
  if (robots == 0) return {};
  std::string text = ", " + std::to_string(robots) + (robots == 1 ? " robot" : " robots") + ": generation " +
                     std::to_string(genMin) + (genMax != genMin ? "-" + std::to_string(genMax) : std::string()) + ", " +
                     std::to_string(evaluations) + " evaluations";
  char figures[96];
  if (best) {
    std::snprintf(figures, sizeof figures, ", best %.4g", *best);
    text += figures;
  }
  if (lastCount > 0) {
    std::snprintf(figures, sizeof figures, ", mean last %.4g", lastSum / static_cast<double>(lastCount));
    text += figures;
  }
  return text;
}

// SIGINT and SIGTERM end the run after the current tick (see the top).
void catchInterrupts() {
  struct sigaction sa {};
  sa.sa_handler = onInterrupt;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESETHAND;  // a second signal ends the process at once
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

// --plugin-path folders must be folders; --allow-plugin files regular files.
void checkPluginFlags(const sim::PluginTrust& t) {
  std::error_code ec;
  for (const auto& d : t.folders)
    if (!fs::is_directory(d, ec))
      throw annevo::UserError(
          "--plugin-path: " + std::string(fs::exists(d, ec) ? "is not a folder" : "no such folder") +
              "; expected a folder of trusted plugin libraries",
          d);
  for (const auto& f : t.allowed)
    if (!fs::is_regular_file(f, ec))
      throw annevo::UserError(
          "--allow-plugin: " + std::string(fs::exists(f, ec) ? "is not a regular file" : "no such file") +
              "; expected the plugin library file to trust",
          f);
}

std::string defaultOutputDir(std::uint64_t seed) {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  localtime_r(&now, &tm);
  std::ostringstream os;
  os << "runs/" << std::put_time(&tm, "%Y%m%d-%H%M%S") << "-seed" << seed;
  std::string base = os.str(), dir = base;
  for (int i = 2; fs::exists(dir); ++i) dir = base + "-" + std::to_string(i);
  return dir;
}

// The pose trace, written to a temporary file beside FILE and renamed when
// complete (docs/files.md). In a run with checkpoints the temporary file is
// FILE.partial, which a resume cuts back to its length at the checkpoint and
// continues.
class Trace {
 public:
  // `resumeAt`: the length of FILE.partial to continue from.
  Trace(const std::string& file, bool checkpoints, std::optional<std::uint64_t> resumeAt) : file_(file) {
    if (!checkpoints) {
      atomic_.emplace(file, "--trace");
    } else {
      target_ = annevo::checkOutputFile(file, "--trace");  // a symbolic link's target is replaced, the link stays
      guarded([&] {
        partial_.open(target_ + ".partial", "--trace", resumeAt.has_value());
        if (resumeAt) partial_.truncate(*resumeAt);
      });
    }
    stream() << std::setprecision(9);
    if (!resumeAt) stream() << "time,robot,x,y,z,yaw\n";
  }
  // Ended by an error (not by a kill): no partial file stays behind.
  ~Trace() {
    if (atomic_ || committed_) return;
    try {
      partial_.close();
    } catch (const annevo::UserError&) {  // the run's own error is the one to report
    }
    std::error_code ec;
    fs::remove(target_ + ".partial", ec);
  }
  Trace(const Trace&) = delete;
  Trace& operator=(const Trace&) = delete;
  void write(sim::Simulation& s) {
    std::ostream& out = stream();
    for (sim::Robot* r : s.gameManager().robots()) {
      const sim::Pose p = r->pose();
      out << s.time() << ',' << annevo::csvField(r->name()) << ',' << p.x << ',' << p.y << ',' << p.z << ',' << p.yaw
          << '\n';
    }
  }
  // Bytes written so far (checkpoints only).
  std::uint64_t size() {
    std::uint64_t n = 0;
    guarded([&] { n = partial_.size(); });
    return n;
  }
  void commit() {
    if (atomic_) return atomic_->commit();
    guarded([&] { partial_.close(); });
    std::error_code ec;
    fs::rename(target_ + ".partial", target_, ec);
    if (ec) throw annevo::UserError("--trace: cannot rename " + target_ + ".partial to it: " + ec.message(), file_);
    committed_ = true;
  }

 private:
  std::ostream& stream() { return atomic_ ? atomic_->stream() : partial_.stream(); }
  // Errors of the partial file name the trace file.
  template <class F>
  void guarded(F f) {
    try {
      f();
    } catch (const annevo::UserError& e) {
      throw annevo::UserError(e.message(), file_);
    }
  }
  std::string file_, target_;
  std::optional<annevo::AtomicOutput> atomic_;
  annevo::StreamedOutput partial_;
  bool committed_ = false;
};

// An output file named on the command line is checked before the run, not
// after it (docs/files.md): its folder must exist, and it must be a regular
// file or nothing.
void checkOutputFile(const std::string& path, const std::string& flag) {
  if (!path.empty()) annevo::checkOutputFile(path, flag);
}

// --list-controllers: the controller types the scenario's plugins register
// (or libann.so's, without a scenario), each with its parameter table.
int listControllers(const std::string& scenarioFile, const sim::PluginTrust& trust) {
  sim::Scenario scenario;
  if (!scenarioFile.empty()) {
    sim::GetConfig config;
    config.setPluginTrust(trust);
    config.parseFile(scenarioFile);
    scenario = config.scenario();
    scenario.robots.clear();
    scenario.controllers.clear();
  } else {
    const std::string ann = sim::resolvePluginPath("libann.so", ".", trust, "", 0);
    scenario.pluginTrust = trust;
    scenario.plugins.push_back(sim::PluginSpec{"libann.so", "", ann, {}, 0});
  }
  sim::Simulation world(scenario, sim::RunOptions{});
  sim::GameManager& gm = world.gameManager();
  for (const std::string& name : gm.controllerTypes()) {
    const sim::GameManager::ControllerType* type = gm.controllerType(name);
    std::cout << name << (type->description.empty() ? "" : " - " + type->description) << "\n";
    if (!type->params.empty()) std::cout << annevo::describeSpecs(type->params);
    std::cout << "\n";
  }
  return 0;
}

int run(const Options& o) {
  const bool wantsPictures = o.gui || !o.screenshot.empty() || !o.screenshotEvery.empty();
#ifndef SWARMSIM_HAVE_RENDER
  if (wantsPictures)
    throw annevo::UserError("this swarmsim was built without OpenSceneGraph; --gui and --screenshot are unavailable");
#endif
  long long every = 0;
  std::string everyDir;
  if (!o.screenshotEvery.empty()) {
    const annevo::ParamOrigin flag{"--screenshot-every K DIR", {}, 0, {}, ""};
    every = annevo::parseValue(screenshotEverySpec(), o.screenshotEvery[0], flag).numbers.at(0);
    everyDir = o.screenshotEvery[1];
  }

  sim::GetConfig config;
  config.setPluginTrust(o.pluginTrust);
  config.parseFile(o.scenario);
  sim::Scenario scenario = config.scenario();
  std::vector<std::string> external;
  for (const auto& r : scenario.robots)
    if (r.external) external.push_back(r.name);
  if (o.ros) {
#ifndef SWARMSIM_HAVE_ROS
    throw annevo::UserError("this swarmsim was built without ROS 1 (libroscpp-dev); --ros is unavailable");
#endif
    if (external.empty())
      throw annevo::UserError("--ros: no <Robot external=\"true\">; expected at least one robot controlled from outside",
                              o.scenario);
    // Their controllers run outside (annevo-robot).
    std::erase_if(scenario.controllers, [&](const sim::ControllerSpec& c) {
      return std::find(external.begin(), external.end(), c.robotToControl) != external.end();
    });
  }
  const std::uint64_t seed = o.seed.value_or(scenario.world.seed);
  const bool resuming = !o.resume.empty();
  const std::string outputDir = resuming ? o.resume : o.output.empty() ? defaultOutputDir(seed) : o.output;
  if (o.output.empty() && !resuming) annevo::createOutputFolder("runs", "the default output folder");
  if (!resuming) sim::createRunFolder(outputDir, "--output", o.force);
  checkOutputFile(o.trace, "--trace");  // after the output folder, which may hold them
  checkOutputFile(o.screenshot, "--screenshot");
  if (!everyDir.empty()) annevo::createOutputFolder(everyDir, "--screenshot-every");
  if (wantsPictures && !std::getenv("DISPLAY"))
    throw annevo::UserError(
        "--gui/--screenshot need an X display and DISPLAY is unset; for pictures without a "
        "screen run under Xvfb: xvfb-run -a swarmsim SCENARIO.xml --screenshot out.png");

  const double dt = scenario.world.timeStep;
  std::uint64_t total = 0;
  if (o.steps) {
    total = static_cast<std::uint64_t>(*o.steps);
  } else {
    const double seconds = o.seconds ? *o.seconds : scenario.world.duration;
    if (seconds / dt > static_cast<double>(kMaxSteps))
      throw annevo::UserError((o.seconds ? "--seconds " : "<World duration> ") + annevo::numberText(seconds) +
                              " at a time step of " + annevo::numberText(dt) + " s is more than " +
                              std::to_string(kMaxSteps) + " ticks; expected at most that many");
    total = static_cast<std::uint64_t>(std::llround(seconds / dt));
  }

  // Checkpoints (docs/checkpoints.md): a tick count, 0 = none.
  const double checkpointEvery = o.checkpointEvery.value_or(kDefaultCheckpointEvery);
  std::uint64_t checkpointTicks = 0;
  if (checkpointEvery > 0) {
    const double ticks = std::round(checkpointEvery / dt);
    if (ticks < 1)
      throw annevo::UserError("--checkpoint-every " + annevo::numberText(checkpointEvery) +
                              " is less than one time step (" + annevo::numberText(dt) +
                              " s); expected 0 (no checkpoints) or at least one time step");
    checkpointTicks = ticks > static_cast<double>(kMaxSteps) ? static_cast<std::uint64_t>(kMaxSteps)
                                                             : static_cast<std::uint64_t>(ticks);
  }
  const std::string manifestFile = (fs::path(outputDir) / "manifest.json").string();
  const std::string checkpointFile = (fs::path(outputDir) / "checkpoint.bin").string();
  // --resume: the checkpoint, checked against this build and the files the run read.
  std::optional<sim::Checkpoint> resumed;
  std::vector<std::string> overridden;
  if (resuming) {
    std::error_code ec;
    if (!fs::exists(checkpointFile, ec))
      throw annevo::UserError("no checkpoint to resume from: the run wrote none (checkpoints come every "
                              "--checkpoint-every simulated seconds, 60 by default, when every component of the "
                              "run can be saved; see its manifest.json); expected " +
                                  checkpointFile,
                              outputDir);
    resumed = sim::readCheckpoint(checkpointFile);
    overridden = sim::checkpointDifferences(resumed->header);
    if (!overridden.empty()) {
      std::string list;
      for (const auto& d : overridden) list += "\n  " + d;
      if (!o.force)
        throw annevo::UserError("cannot resume: the run is not the one of the checkpoint:" + list +
                                    "\nexpected the same annevo build and the same files (--force resumes anyway, "
                                    "and the result may differ from an uninterrupted run)",
                                checkpointFile);
      if (!o.quiet) std::fprintf(stderr, "swarmsim: --force: resuming although:%s\n", list.c_str());
    }
  }

  annevo::run::Manifest manifest("swarmsim", o.argc, o.argv);
  if (resuming) manifest.continueFrom(manifestFile);
  manifest.setSeed(seed);
  manifest.addFile("scenario", o.scenario);
  auto simulation = std::make_unique<sim::Simulation>(scenario, sim::RunOptions{outputDir, seed, resuming});
  std::string offlineName;
  sim::OfflineEvolution* offline = sim::offlineController(*simulation, &offlineName);
  if (offline) {
    // The host world is not stepped: flags about its ticks have nothing to act on.
    const std::pair<bool, const char*> stepping[] = {{o.seconds.has_value(), "--seconds"},
                                                     {o.steps.has_value(), "--steps"},
                                                     {!o.trace.empty(), "--trace"},
                                                     {o.sceneEvery > 0, "--scene-every"},
                                                     {o.gui, "--gui"},
                                                     {!o.screenshot.empty(), "--screenshot"},
                                                     {every > 0, "--screenshot-every"},
                                                     {o.ros, "--ros"},
                                                     {o.rays, "--rays"}};
    for (const auto& [given, flag] : stepping)
      if (given)
        throw annevo::UserError(std::string(flag) + ": controller '" + offlineName +
                                    "' evolves offline (mode=offline) in fresh worlds, so no world of this run is "
                                    "stepped or shown; expected no " +
                                    flag,
                                o.scenario);
  } else if (o.workers > 1) {
    throw annevo::UserError("--workers " + std::to_string(o.workers) +
                                ": expected --seeds, or a scenario with a controller in mode=offline (an online run "
                                "is one world in one process)",
                            o.scenario);
  }
  for (const sim::detail::LoadedPlugin& p : sim::detail::loadedPlugins()) {
    manifest.addFile("plugin", p.path, p.sha256);
    if (!o.quiet) std::fprintf(stderr, "swarmsim: plugin %s sha256 %s\n", p.path.c_str(), p.sha256.c_str());
  }
  for (const auto& [role, path] : simulation->inputFiles()) manifest.addFile(role, path);
  // Checkpoints need a world the host may rebuild and components that save
  // themselves; the default interval gives way quietly, a given one is an error.
  std::string noCheckpoints;
  if (checkpointTicks > 0) {
    if (offline)
      noCheckpoints = "controller '" + offlineName + "' evolves offline (mode=offline), which is not checkpointed";
    else if (wantsPictures)
      noCheckpoints = "--gui and --screenshot show one world for the whole run";
    else if (o.ros)
      noCheckpoints = "--ros runs robots outside swarmsim";
    else if (o.sceneEvery > 0)
      noCheckpoints = "--scene-every records a scene that a rebuilt world would start again";
    else
      try {
        (void)simulation->saveState();
      } catch (const annevo::UserError& e) {
        noCheckpoints = e.what();
      }
  }
  if (!noCheckpoints.empty()) {
    if (o.checkpointEvery || resuming)
      throw annevo::UserError("--checkpoint-every " + annevo::numberText(checkpointEvery) + ": " + noCheckpoints +
                              (noCheckpoints.find("expected") == std::string::npos
                                   ? "; expected --checkpoint-every 0 for this run"
                                   : ""));
    if (!offline && !wantsPictures && !o.ros && o.sceneEvery == 0 && !o.quiet)
      std::fprintf(stderr, "swarmsim: no checkpoints: %s\n", noCheckpoints.c_str());
    checkpointTicks = 0;
  }
  manifest.setCheckpointEvery(checkpointTicks > 0 ? checkpointEvery : 0);
  // The run's part of a checkpoint: ticks done, the interval, the trace's length; then the world's.
  std::uint64_t done = 0;
  std::optional<std::uint64_t> traceAt;
  std::string worldState;
  if (resumed) {
    annevo::StateReader in(resumed->body, checkpointFile);
    in.tag("swarmsim");
    done = in.u64();
    const std::size_t at = in.position();
    if (const std::uint64_t ticks = in.u64(); ticks != checkpointTicks)
      in.failAt(at, "the checkpoint interval of these flags (" + std::to_string(checkpointTicks) + " ticks)",
                std::to_string(ticks));
    if (in.boolean()) traceAt = in.u64();
    if (traceAt.has_value() != !o.trace.empty())
      in.fail(o.trace.empty() ? "a run without --trace" : "a run with --trace", traceAt ? "a trace" : "none");
    worldState = in.str();
    in.expectEnd();
    simulation->loadState(worldState, checkpointFile);
    manifest.noteResume(simulation->tick(), simulation->time(), overridden);
  }
  catchInterrupts();  // from when the manifest says "running": a signal ends the run before its first tick too
  manifest.write(manifestFile, "running");
  if (o.rays) simulation->recordRays(true);
#ifdef SWARMSIM_HAVE_ROS
  if (o.ros) {
    auto bridge = std::make_unique<sim::RosBridge>(simulation->gameManager(), external, o.rosTimeout, o.scenario);
    bridge->waitForControllers();
    simulation->gameManager().addComponent(std::move(bridge));
  }
#endif
  std::optional<Trace> trace;
  if (!o.trace.empty()) {
    trace.emplace(o.trace, checkpointTicks > 0, traceAt);
    if (!traceAt) trace->write(*simulation);
  }
  std::optional<sim::SceneRecorder> scene;
  if (o.sceneEvery > 0) scene.emplace(*simulation, (fs::path(outputDir) / "scene.jsonl").string(), o.sceneEvery);
#ifdef SWARMSIM_HAVE_RENDER
  sim::RenderOptions ro;
  ro.showRays = o.rays;
  std::unique_ptr<sim::Renderer> window, offscreen;
  if (o.gui) window = std::make_unique<sim::Renderer>(*simulation, sim::Renderer::Mode::Window, ro);
  if (!o.screenshot.empty() || every > 0)
    offscreen = std::make_unique<sim::Renderer>(*simulation, sim::Renderer::Mode::Offscreen, ro);
  sim::Renderer* pictures = offscreen.get();
  int shot = 0;
  auto snapshot = [&] {
    char name[32];
    std::snprintf(name, sizeof name, "frame_%06d.png", shot++);
    pictures->writeScreenshot((fs::path(everyDir) / name).string());
  };
  if (every > 0) snapshot();
#endif

  // --progress (annevo::cli::Progress); --quiet is never.
  annevo::cli::Progress progress(o.quiet ? annevo::cli::ProgressMode::Never : o.progress, "swarmsim: ");
  const auto start = std::chrono::steady_clock::now();
  // In the window, about real time: enough ticks per frame for 1/60 s.
  const std::uint64_t perFrame = std::max<std::uint64_t>(1, static_cast<std::uint64_t>(std::llround((1.0 / 60) / dt)));
  // An error during the run still leaves a manifest that says so.
  struct FailedRun {
    annevo::run::Manifest& manifest;
    const std::string& file;
    std::unique_ptr<sim::Simulation>& simulation;
    bool ended = false;
    ~FailedRun() {
      if (ended) return;
      try {
        if (simulation)
          for (const auto& [role, path] : simulation->inputFiles()) manifest.addFile(role, path);
        manifest.write(file, "failed");
      } catch (...) {  // the run's own error is the one to report
      }
    }
  } failedRun{manifest, manifestFile, simulation};
  std::optional<sim::OfflineSummary> offlineRun;
  if (offline)
    offlineRun = sim::runOffline(scenario, offlineName, *offline, o.workers, interruptSignal,
                                 [&](const sim::OfflineSummary& s) {
                                   if (!progress.due()) return;
                                   const double wall =
                                       std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
                                   progress.show("offline, " + std::to_string(s.worlds) + " evaluation worlds in " +
                                                 annevo::cli::durationText(wall) +
                                                 evolutionProgress(simulation->gameManager().controllers()));
                                 });
#ifdef SWARMSIM_HAVE_RENDER
  // The window's pace: a frame every perFrame ticks, at the window's speed
  // (real time by default; keys in render.h). Paused, it only redraws.
  auto nextFrame = std::chrono::steady_clock::now();
  auto waitWhilePaused = [&] {
    sim::Renderer::Controls& c = window->controls();
    while (c.paused && c.steps == 0 && !interruptSignal) {
      if (!window->frame()) return false;
      std::this_thread::sleep_for(std::chrono::milliseconds(16));
    }
    if (c.paused && c.steps > 0) --c.steps;
    return true;
  };
#endif
  // A checkpoint: the state to checkpoint.bin, then the world rebuilt from
  // the scenario and restored from those bytes, exactly as --resume does.
  const std::uint64_t startDone = done;
  auto checkpoint = [&] {
    const std::string state = simulation->saveState();
    annevo::StateWriter host;
    host.tag("swarmsim");
    host.u64(done);
    host.u64(checkpointTicks);
    host.boolean(trace.has_value());
    if (trace) host.u64(trace->size());
    host.str(state);
    for (const auto& [role, path] : simulation->inputFiles()) manifest.addFile(role, path);
    sim::CheckpointHeader header;
    header.version = annevo::run::Manifest::version();
    header.commit = annevo::run::Manifest::gitCommit();
    header.files = manifest.files();
    header.time = simulation->time();
    header.tick = simulation->tick();
    sim::writeCheckpoint(checkpointFile, header, host.bytes());
    simulation.reset();
    simulation = std::make_unique<sim::Simulation>(scenario, sim::RunOptions{outputDir, seed, true});
    simulation->loadState(state, checkpointFile);
    if (o.rays) simulation->recordRays(true);
    manifest.noteCheckpoint(header.tick, header.time);
    manifest.write(manifestFile, "running");
  };
  while (!offline && done < total && !simulation->gameManager().stopRequested() && !interruptSignal) {
#ifdef SWARMSIM_HAVE_RENDER
    if (window && !waitWhilePaused()) break;  // the window was closed
#endif
    simulation->step();
    ++done;
    if (trace) trace->write(*simulation);
    if (scene) scene->afterTick(*simulation);
    if (checkpointTicks > 0 && simulation->tick() % checkpointTicks == 0 && done < total &&
        !simulation->gameManager().stopRequested() && !interruptSignal)
      checkpoint();
#ifdef SWARMSIM_HAVE_RENDER
    if (every > 0 && done % static_cast<std::uint64_t>(every) == 0) snapshot();
    if (window && (done % perFrame == 0 || window->controls().paused)) {
      if (!window->frame()) break;
      const double speed = window->controls().speed;
      const auto now = std::chrono::steady_clock::now();
      if (speed > 0 && !window->controls().paused) {
        nextFrame += std::chrono::duration_cast<std::chrono::steady_clock::duration>(
            std::chrono::duration<double>(static_cast<double>(perFrame) * dt / speed));
        if (nextFrame < now - std::chrono::milliseconds(250)) nextFrame = now;  // behind: do not race to catch up
        std::this_thread::sleep_until(nextFrame);
      } else {
        nextFrame = now;
      }
    }
#else
    (void)perFrame;
#endif
    if ((done & 63) == 0 && progress.due()) {
      const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      char text[200];
      std::snprintf(text, sizeof text, "%.1f of %.1f s simulated (%.0f%%), %.2fx real time",
                    simulation->time(), static_cast<double>(total) * dt, 100.0 * static_cast<double>(done) / total,
                    (static_cast<double>(done - startDone) * dt) / wall);
      progress.show(std::string(text) + evolutionProgress(simulation->gameManager().controllers()) + ", about " +
                    annevo::cli::durationText(wall * static_cast<double>(total - done) /
                                              static_cast<double>(std::max<std::uint64_t>(1, done - startDone))) +
                    " to go");
    }
  }
  simulation->finish();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  progress.clear();
#ifdef SWARMSIM_HAVE_RENDER
  if (!o.screenshot.empty()) pictures->writeScreenshot(o.screenshot);
  // The window closes when the run ends (--seconds, --steps, <World duration>).
#endif
  if (trace) trace->commit();
  if (scene) scene->commit(*simulation);
  for (const auto& [role, path] : simulation->inputFiles()) manifest.addFile(role, path);
  const bool stopped = simulation->gameManager().stopRequested();
  manifest.write(manifestFile, interruptSignal ? "interrupted" : stopped ? "stopped" : "finished");
  failedRun.ended = true;
  if (interruptSignal && offlineRun) {
    std::fprintf(stderr, "swarmsim: interrupted by signal %d after %llu evaluation worlds; outputs written to %s\n",
                 static_cast<int>(interruptSignal), (unsigned long long)offlineRun->worlds, outputDir.c_str());
    return 128 + interruptSignal;
  }
  if (interruptSignal) {
    std::fprintf(stderr, "swarmsim: interrupted by signal %d after %llu ticks; outputs written to %s\n",
                 static_cast<int>(interruptSignal), (unsigned long long)done, outputDir.c_str());
    return 128 + interruptSignal;
  }
  if (!o.quiet && offlineRun) {
    const char* on = distributed::Cluster::current().distributed() ? "ranks"
                     : offlineRun->evaluators == 1                 ? "process"
                                                                   : "processes";
    std::printf(
        "swarmsim: offline evolution of '%s': %llu batches, %llu evaluation worlds in %.2f s on %u %s "
        "(%.1f worlds/s), seed %llu, output %s\n",
        offlineName.c_str(), (unsigned long long)offlineRun->batches, (unsigned long long)offlineRun->worlds, wall,
        offlineRun->evaluators, on, wall > 0 ? offlineRun->worlds / wall : 0.0, (unsigned long long)seed,
        outputDir.c_str());
  } else if (!o.quiet)
    std::printf("swarmsim: %llu ticks (%.2f s simulated) in %.2f s, %.0f steps/s, seed %llu, output %s\n",
                (unsigned long long)done, done * dt, wall, wall > 0 ? done / wall : 0.0, (unsigned long long)seed,
                outputDir.c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
#ifdef SWARMSIM_HAVE_ROS
  // ROS takes its NAME:=NEW remappings (and __master, __name) out of argv; it
  // contacts no master before --ros needs one.
  ros::init(argc, argv, "swarmsim", ros::init_options::NoSigintHandler);
#endif
  using annevo::ParamSpec;
  CLI::App app{"swarmsim: the annevo simulator host (ODE physics, OpenSceneGraph pictures, XML scenarios, plugins)"};
  Options o;
  app.add_option("scenario", o.scenario, "Scenario file (docs/scenario-format.md)")->check(annevo::cli::fileName());
  // Numbers through the parameter layer: finite ranges, one syntax (docs/parameters.md).
  annevo::cli::Flags numbers(
      app, {ParamSpec::real("seconds", 60, 0, kMaxSeconds, "simulated seconds to run (default: <World duration>)"),
            ParamSpec::integer("steps", 0, 0, kMaxSteps, "ticks to run"),
            ParamSpec::seed("seed", 1, "run seed (default: <World seed>)"),
            ParamSpec::integer("scene_every", 0, 1, 1000000000,
                               "record the scene every K ticks into OUTPUT/scene.jsonl, the replay of `annevo report` "
                               "(docs/report.md)"),
            ParamSpec::real("ros_timeout", 10, 0.001, 3600,
                            "wall seconds to wait for a controller to connect or answer a tick"),
            ParamSpec::real("checkpoint_every", kDefaultCheckpointEvery, 0, kMaxSeconds,
                            "simulated seconds between checkpoints into OUTPUT/checkpoint.bin, 0 = none; part of the "
                            "run's definition (docs/checkpoints.md)")});
  numbers.option("seconds")->excludes(numbers.option("steps"));
  app.add_option("--output", o.output,
                 "The run's output folder, handed to plugins; its parent must exist (default: runs/DATE-TIME-seedS)")
      ->check(annevo::cli::fileName());
  app.add_flag("--force", o.force,
               "Write into a non-empty --output folder (an earlier run's files of the same names are replaced, "
               "others stay); with --resume, resume although the build or a file the run read changed");
  std::string resume;
  app.add_option("--resume", resume,
                 "Continue the run in folder DIR from its last checkpoint, with the scenario and flags of "
                 "DIR/manifest.json (docs/checkpoints.md)")
      ->type_name("DIR")
      ->check(annevo::cli::fileName());
  app.add_option("--trace", o.trace, "Write every robot's pose each tick as CSV (time,robot,x,y,z,yaw)")
      ->check(annevo::cli::fileName());
  app.add_flag("--gui", o.gui, "Open a window (orbit camera: drag to rotate, wheel to zoom)");
  app.add_option("--screenshot", o.screenshot, "Write a picture of the final scene (PNG)")
      ->check(annevo::cli::fileName());
  app.add_option("--screenshot-every", o.screenshotEvery, "Write a picture every K ticks into DIR")
      ->expected(2)
      ->type_name("K DIR")
      ->check(annevo::cli::fileName());
  app.add_flag("--rays", o.rays, "Draw sensor rays in pictures");
  app.add_flag("--quiet", o.quiet, "No progress line or summary");
  annevo::cli::addProgressFlag(app, o.progress);
  app.add_flag("--ros", o.ros,
               "Robots with external=\"true\" take their controller from ROS topics, at simulated time "
               "(docs/real-robot.md)");
  app.add_option("--plugin-path", o.pluginTrust.folders,
                 "A trusted plugin folder: bare library names (libann.so) are looked up here first; repeatable "
                 "(also ANNEVO_PLUGIN_PATH; docs/plugin.md)")
      ->type_name("DIR")
      ->check(annevo::cli::fileName());
  app.add_option("--allow-plugin", o.pluginTrust.allowed,
                 "Trust this plugin library file wherever it is (a scenario that names a plugin runs its code); "
                 "repeatable")
      ->type_name("FILE")
      ->check(annevo::cli::fileName());
  bool list = false;
  app.add_flag("--list-controllers", list,
               "List the controller types of the scenario's plugins (or of libann.so) with their parameters");
  std::string seeds;
  CLI::Option* seedsOption =
      app.add_option("--seeds", seeds, "Run every seed (e.g. 1-30 or 1,4,10-12) into OUTPUT/seed-K (needs --output)")
          ->type_name("SEEDS");
  for (const char* other :
       {"--seed", "--trace", "--gui", "--screenshot", "--screenshot-every", "--ros", "--list-controllers"})
    seedsOption->excludes(app.get_option(other));
  app.add_option("--workers", o.workers,
                 "With --seeds: seeds run at once on this machine; with a scenario in offline mode: processes "
                 "evaluating its networks (default 1)")
      ->check(CLI::Range(1u, 256u));
  // Under mpirun, --seeds spreads the seeds over the ranks, an offline scenario its evaluations; anything else
  // runs on rank 0 only, the other ranks waiting for evaluations until rank 0 ends.
  distributed::Cluster& cluster = distributed::Cluster::join(argc, argv);
  return cluster.leave(annevo::cli::runMain("swarmsim", app, argc, argv, [&] {
    if (!cluster.root() && seeds.empty()) return sim::serveRank(o.scenario, o.pluginTrust);
    struct StopRanks {  // rank 0 of a run that is not --seeds: the serving ranks end with it
      distributed::Cluster& c;
      bool on;
      ~StopRanks() {
        if (on) distributed::stopWorkers(c);
      }
    } stopRanks{cluster, cluster.distributed() && seeds.empty()};
    o.argc = argc;
    o.argv = argv;
    // --resume DIR: the command of DIR/manifest.json, parsed again in its working folder.
    static std::vector<std::string> recorded;
    static std::vector<const char*> recordedArgv;
    if (!resume.empty()) {
      for (CLI::Option* opt : app.get_options())
        if (opt->count() > 0 && opt->get_name() != "--resume" && opt->get_name() != "--force" &&
            opt->get_name() != "--quiet" && opt->get_name() != "--progress")
          throw annevo::UserError("--resume DIR takes the scenario and flags from DIR/manifest.json; expected only "
                                  "--force, --quiet or --progress beside it, found " +
                                  (opt->get_name().empty() ? std::string("a scenario") : opt->get_name()));
      const std::string dir = fs::absolute(resume).lexically_normal().string();
      const std::string manifestFile = (fs::path(dir) / "manifest.json").string();
      std::error_code ec;
      const auto seedFolders = [&] {
        for (const auto& e : fs::directory_iterator(dir, ec))
          if (e.is_directory(ec) && e.path().filename().string().rfind("seed-", 0) == 0) return true;
        return false;
      };
      if (!fs::exists(manifestFile, ec) && seedFolders())
        throw annevo::UserError("holds the seed folders of a --seeds run: each seed's folder resumes on its own; "
                                "expected swarmsim --resume " + dir + "/seed-K",
                                dir);
      const annevo::run::RecordedCommand rc = annevo::run::readRecordedCommand(manifestFile);
      if (rc.program != "swarmsim")
        throw annevo::UserError("is the manifest of '" + rc.program + "'; expected a swarmsim run folder",
                                manifestFile);
      if (std::find(rc.command.begin(), rc.command.end(), "--seeds") != rc.command.end())
        throw annevo::UserError("holds a --seeds run: each seed's folder resumes on its own; expected "
                                "swarmsim --resume " + dir + "/seed-K",
                                manifestFile);
      const bool force = o.force, quiet = o.quiet;
      const annevo::cli::ProgressMode progress = o.progress;
      recorded = rc.command;
      for (const auto& a : recorded) recordedArgv.push_back(a.c_str());
      if (!rc.workingDirectory.empty() && fs::is_directory(rc.workingDirectory, ec))
        fs::current_path(rc.workingDirectory, ec);
      app.clear();
      try {
        app.parse(static_cast<int>(recordedArgv.size()), recordedArgv.data());
      } catch (const CLI::ParseError& e) {
        throw annevo::UserError("has a command this swarmsim cannot parse (" + std::string(e.what()) +
                                    "); expected the command of a swarmsim run",
                                manifestFile);
      }
      o.force = force;
      o.quiet = o.quiet || quiet;
      if (progress != annevo::cli::ProgressMode::Auto) o.progress = progress;
      o.resume = dir;
      o.argc = static_cast<int>(recordedArgv.size());
      o.argv = recordedArgv.data();
      if (!seeds.empty()) throw annevo::UserError("holds a --seeds run; expected a single run's folder", manifestFile);
    }
    checkPluginFlags(o.pluginTrust);
    if (list) return listControllers(o.scenario, o.pluginTrust);
    if (o.scenario.empty()) throw annevo::UserError("a scenario file is required (e.g. scenarios/food_gathering.xml)");
    const annevo::ParamSet n = numbers.parse();
    if (n.wasGiven("seconds")) o.seconds = n.getDouble("seconds");
    if (n.wasGiven("steps")) o.steps = n.getInt("steps");
    if (n.wasGiven("seed")) o.seed = n.getSeed("seed");
    if (n.wasGiven("scene_every")) o.sceneEvery = static_cast<std::uint64_t>(n.getInt("scene_every"));
    o.rosTimeout = n.getDouble("ros_timeout");
    if (n.wasGiven("checkpoint_every")) o.checkpointEvery = n.getDouble("checkpoint_every");
    if (!seeds.empty()) {
      if (o.output.empty()) throw annevo::UserError("--seeds needs --output DIR (every seed runs into DIR/seed-K)");
      return sim::runSeeds(argc, argv, seeds, o.output, o.workers, o.force);
    }
    return run(o);
  }));
}
