// swarmsim host internals — pictures with OpenSceneGraph (only src/sim/render*).
// Headless runs never construct a Renderer, so they never touch OpenGL.
#pragma once

#include <memory>
#include <string>

#include "simulation.h"

namespace sim {

struct RenderOptions {
  int width = 1024;
  int height = 768;
  bool showRays = false;  // draw the latest IR and camera rays
};

class Renderer {
 public:
  enum class Mode { Window, Offscreen };
  // Opens a window (orbit camera) or a pbuffer. Throws annevo::UserError when
  // there is no X display (DISPLAY unset or unreachable).
  Renderer(Simulation& simulation, Mode mode, RenderOptions options);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // Syncs the scene with the simulation and draws one frame; false once the
  // window was closed. A window shows the simulated time, the speed and the
  // keys in a corner and every robot's name above it.
  bool frame();
  // The window's keys (docs/swarmsim.md, "The viewer"): p pauses and
  // resumes, s (or n) advances one tick while paused, + and - double and halve
  // the speed (relative to real time), 0 runs as fast as it can.
  struct Controls {
    bool paused = false;
    int steps = 0;       // single steps asked for while paused, not yet done
    double speed = 1.0;  // simulated seconds per wall second; 0: as fast as possible
  };
  Controls& controls();
  // Draws a frame and writes it as an image (format by extension, e.g. .png).
  void writeScreenshot(const std::string& file);

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace sim
