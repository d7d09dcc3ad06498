// swarmsim — the simulator host command (issue 7; thesis 5.2: the Delta3D
// executable that loads the simulation, which loads the plugins).
//
//   swarmsim SCENARIO.xml [--seconds T | --steps N] [--seed S] [--output DIR]
//            [--trace FILE.csv] [--scene-every K] [--gui] [--screenshot FILE]
//            [--screenshot-every K DIR] [--rays] [--quiet] [--ros [--ros-timeout S]]
//            [--plugin-path DIR]... [--allow-plugin FILE]...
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
  bool force = false;  // --force: write into a non-empty --output folder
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
// complete (docs/files.md).
class Trace {
 public:
  explicit Trace(const std::string& file) : out_(file, "--trace") {
    out_.stream() << "time,robot,x,y,z,yaw\n" << std::setprecision(9);
  }
  void write(sim::Simulation& s) {
    std::ostream& out = out_.stream();
    for (sim::Robot* r : s.gameManager().robots()) {
      const sim::Pose p = r->pose();
      out << s.time() << ',' << annevo::csvField(r->name()) << ',' << p.x << ',' << p.y << ',' << p.z << ',' << p.yaw
          << '\n';
    }
  }
  void commit() { out_.commit(); }

 private:
  annevo::AtomicOutput out_;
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
  const std::string outputDir = o.output.empty() ? defaultOutputDir(seed) : o.output;
  if (o.output.empty()) annevo::createOutputFolder("runs", "the default output folder");
  sim::createRunFolder(outputDir, "--output", o.force);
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

  annevo::run::Manifest manifest("swarmsim", o.argc, o.argv);
  manifest.setSeed(seed);
  manifest.addFile("scenario", o.scenario);
  const std::string manifestFile = (fs::path(outputDir) / "manifest.json").string();
  sim::Simulation simulation(scenario, sim::RunOptions{outputDir, seed});
  std::string offlineName;
  sim::OfflineEvolution* offline = sim::offlineController(simulation, &offlineName);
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
  for (const auto& [role, path] : simulation.inputFiles()) manifest.addFile(role, path);
  catchInterrupts();  // from when the manifest says "running": a signal ends the run before its first tick too
  manifest.write(manifestFile, "running");
  if (o.rays) simulation.recordRays(true);
#ifdef SWARMSIM_HAVE_ROS
  if (o.ros) {
    auto bridge = std::make_unique<sim::RosBridge>(simulation.gameManager(), external, o.rosTimeout, o.scenario);
    bridge->waitForControllers();
    simulation.gameManager().addComponent(std::move(bridge));
  }
#endif
  std::optional<Trace> trace;
  if (!o.trace.empty()) {
    trace.emplace(o.trace);
    trace->write(simulation);
  }
  std::optional<sim::SceneRecorder> scene;
  if (o.sceneEvery > 0) scene.emplace(simulation, (fs::path(outputDir) / "scene.jsonl").string(), o.sceneEvery);
#ifdef SWARMSIM_HAVE_RENDER
  sim::RenderOptions ro;
  ro.showRays = o.rays;
  std::unique_ptr<sim::Renderer> window, offscreen;
  if (o.gui) window = std::make_unique<sim::Renderer>(simulation, sim::Renderer::Mode::Window, ro);
  if (!o.screenshot.empty() || every > 0)
    offscreen = std::make_unique<sim::Renderer>(simulation, sim::Renderer::Mode::Offscreen, ro);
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
  std::uint64_t done = 0;
  // An error during the run still leaves a manifest that says so.
  struct FailedRun {
    annevo::run::Manifest& manifest;
    const std::string& file;
    sim::Simulation& simulation;
    bool ended = false;
    ~FailedRun() {
      if (ended) return;
      try {
        for (const auto& [role, path] : simulation.inputFiles()) manifest.addFile(role, path);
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
                                                 evolutionProgress(simulation.gameManager().controllers()));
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
  while (!offline && done < total && !simulation.gameManager().stopRequested() && !interruptSignal) {
#ifdef SWARMSIM_HAVE_RENDER
    if (window && !waitWhilePaused()) break;  // the window was closed
#endif
    simulation.step();
    ++done;
    if (trace) trace->write(simulation);
    if (scene) scene->afterTick(simulation);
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
                    simulation.time(), static_cast<double>(total) * dt, 100.0 * static_cast<double>(done) / total,
                    simulation.time() / wall);
      progress.show(std::string(text) + evolutionProgress(simulation.gameManager().controllers()) + ", about " +
                    annevo::cli::durationText(wall * static_cast<double>(total - done) / static_cast<double>(done)) +
                    " to go");
    }
  }
  simulation.finish();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  progress.clear();
#ifdef SWARMSIM_HAVE_RENDER
  if (!o.screenshot.empty()) pictures->writeScreenshot(o.screenshot);
  // The window closes when the run ends (--seconds, --steps, <World duration>).
#endif
  if (trace) trace->commit();
  if (scene) scene->commit(simulation);
  for (const auto& [role, path] : simulation.inputFiles()) manifest.addFile(role, path);
  const bool stopped = simulation.gameManager().stopRequested();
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
                            "wall seconds to wait for a controller to connect or answer a tick")});
  numbers.option("seconds")->excludes(numbers.option("steps"));
  app.add_option("--output", o.output,
                 "The run's output folder, handed to plugins; its parent must exist (default: runs/DATE-TIME-seedS)")
      ->check(annevo::cli::fileName());
  app.add_flag("--force", o.force,
               "Write into a non-empty --output folder (an earlier run's files of the same names are replaced, "
               "others stay)");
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
    checkPluginFlags(o.pluginTrust);
    o.argc = argc;
    o.argv = argv;
    if (list) return listControllers(o.scenario, o.pluginTrust);
    if (o.scenario.empty()) throw annevo::UserError("a scenario file is required (e.g. scenarios/food_gathering.xml)");
    const annevo::ParamSet n = numbers.parse();
    if (n.wasGiven("seconds")) o.seconds = n.getDouble("seconds");
    if (n.wasGiven("steps")) o.steps = n.getInt("steps");
    if (n.wasGiven("seed")) o.seed = n.getSeed("seed");
    if (n.wasGiven("scene_every")) o.sceneEvery = static_cast<std::uint64_t>(n.getInt("scene_every"));
    o.rosTimeout = n.getDouble("ros_timeout");
    if (!seeds.empty()) {
      if (o.output.empty()) throw annevo::UserError("--seeds needs --output DIR (every seed runs into DIR/seed-K)");
      return sim::runSeeds(argc, argv, seeds, o.output, o.workers, o.force);
    }
    return run(o);
  }));
}
