// bench_sim — swarmsim's step against a bare ODE loop over the same bodies,
// rays and contacts, in one run (DESIGN.md "Performance is measured").
//
// Host: N e-pucks with their full default outfit (8 infrared rays, a 32-pixel
// camera = 32 rays, 3 ground sensors), scripted controllers driving circles,
// in a walled arena of the same density at every size (4 robots per m^2);
// one Simulation::step() per iteration (messages, motors,
// collisions, dWorldQuickStep, sensors with noise).
// Bare: the same chassis/wheel/caster bodies, hinge motors, walls, contact
// parameters and 40 rays per robot per step, written directly against ODE.
// Prints steps/s of both, their ratio, and the multiple of real time.
#include <benchmark/benchmark.h>
#include <ode/ode.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "annevo/rng.h"
#include "checked_reporter.h"
#include "config.h"
#include "simulation.h"

namespace {

constexpr double kDt = 0.01;

// The same density at every size: 4 robots per m^2 (a square arena of
// 0.5 m x sqrt(N)), the robots on a grid filling it; one robot in a 1 m arena.
double arenaSize(int robots) { return robots == 1 ? 1.0 : 0.5 * std::sqrt(robots); }

std::vector<std::pair<double, double>> positions(int robots) {
  std::vector<std::pair<double, double>> out;
  const int side = static_cast<int>(std::ceil(std::sqrt(robots)));
  const double spacing = robots == 1 ? 0.0 : arenaSize(robots) / side;
  for (int i = 0; i < robots; ++i) {
    const double x = (i % side - (side - 1) / 2.0) * spacing;
    const double y = (i / side - (side - 1) / 2.0) * spacing;
    out.push_back({x, y});
  }
  return out;
}

std::string scenarioXml(int robots) {
  std::string xml = "<Scenario><World timeStep=\"0.01\"/><Map width=\"" + std::to_string(arenaSize(robots)) +
                    "\" length=\"" + std::to_string(arenaSize(robots)) + "\"/>";
  const auto pos = positions(robots);
  for (int i = 0; i < robots; ++i)
    xml += "<Robot name=\"r" + std::to_string(i) + "\" x=\"" + std::to_string(pos[i].first) + "\" y=\"" +
           std::to_string(pos[i].second) + "\"/>";
  for (int i = 0; i < robots; ++i)
    xml += "<Controller name=\"c" + std::to_string(i) + "\" type=\"Scripted\" robotToControl=\"r" + std::to_string(i) +
           "\"><Param name=\"left\" value=\"4\"/><Param name=\"right\" value=\"5\"/></Controller>";
  return xml + "</Scenario>";
}

// ---- the bare ODE loop -------------------------------------------------

struct BareRobot {
  dBodyID chassis, wl, wr;
  dJointID hl, hr;
  dGeomID geoms[5];
};

struct Bare {
  dWorldID world;
  dSpaceID space;
  dJointGroupID contacts;
  dThreadingImplementationID threading;
  dGeomID ground, ray;
  std::vector<dGeomID> walls;
  std::vector<BareRobot> robots;
  annevo::Rng rng{1};
  std::vector<double> readings;
  dBodyID rayExclude = nullptr;
  double best = 0;
  bool hit = false;

  explicit Bare(int n) {
    dInitODE2(0);
    dAllocateODEDataForThread(dAllocateMaskAll);
    world = dWorldCreate();
    dWorldSetGravity(world, 0, 0, -9.81);
    dWorldSetERP(world, 0.2);
    dWorldSetCFM(world, 1e-6);
    dWorldSetQuickStepNumIterations(world, 20);
    threading = dThreadingAllocateSelfThreadedImplementation();
    dWorldSetStepThreadingImplementation(world, dThreadingImplementationGetFunctions(threading), threading);
    space = dHashSpaceCreate(nullptr);
    dHashSpaceSetLevels(space, -6, 1);
    contacts = dJointGroupCreate(0);
    ground = dCreatePlane(space, 0, 0, 1, 0);
    ray = dCreateRay(nullptr, 1.0);
    dGeomRaySetClosestHit(ray, 1);
    const double w = arenaSize(n), t = 0.02, h = 0.1;
    const double boxes[4][4] = {{0, w / 2 + t / 2, w + 2 * t, t},
                                {0, -w / 2 - t / 2, w + 2 * t, t},
                                {w / 2 + t / 2, 0, t, w},
                                {-w / 2 - t / 2, 0, t, w}};
    for (const auto& b : boxes) {
      dGeomID g = dCreateBox(space, b[2], b[3], h);
      dGeomSetPosition(g, b[0], b[1], h / 2);
      walls.push_back(g);
    }
    for (auto [x, y] : positions(n)) {
      BareRobot r;
      r.chassis = dBodyCreate(world);
      dMass m;
      dMassSetCylinderTotal(&m, 0.17, 3, 0.0375, 0.045);
      dBodySetMass(r.chassis, &m);
      dBodySetPosition(r.chassis, x, y, 0.0285);
      r.geoms[0] = dCreateCylinder(space, 0.0375, 0.045);
      dGeomSetBody(r.geoms[0], r.chassis);
      for (int c = 0; c < 2; ++c) {
        r.geoms[1 + c] = dCreateSphere(space, 0.003);
        dGeomSetBody(r.geoms[1 + c], r.chassis);
        dGeomSetOffsetPosition(r.geoms[1 + c], c ? -0.025 : 0.025, 0, 0.004 - 0.0285);
      }
      dMatrix3 R;
      dRFromAxisAndAngle(R, 1, 0, 0, -M_PI / 2);
      for (int s = 0; s < 2; ++s) {
        dBodyID wb = dBodyCreate(world);
        dMass wm;
        dMassSetCylinderTotal(&wm, 0.015, 3, 0.0205, 0.004);
        dBodySetMass(wb, &wm);
        dBodySetPosition(wb, x, y + (s ? -0.0265 : 0.0265), 0.0205);
        dBodySetRotation(wb, R);
        dBodySetFiniteRotationMode(wb, 1);
        r.geoms[3 + s] = dCreateCylinder(space, 0.0205, 0.004);
        dGeomSetBody(r.geoms[3 + s], wb);
        dJointID hj = dJointCreateHinge(world, nullptr);
        dJointAttach(hj, wb, r.chassis);
        dJointSetHingeAnchor(hj, x, y + (s ? -0.0265 : 0.0265), 0.0205);
        dJointSetHingeAxis(hj, 0, 1, 0);
        dJointSetHingeParam(hj, dParamFMax, 0.01);
        (s ? r.wr : r.wl) = wb;
        (s ? r.hr : r.hl) = hj;
      }
      robots.push_back(r);
    }
    readings.resize(robots.size() * 43);
  }
  ~Bare() {
    dJointGroupDestroy(contacts);
    dSpaceDestroy(space);  // destroys the geoms in it
    dGeomDestroy(ray);
    dWorldSetStepThreadingImplementation(world, nullptr, nullptr);
    dWorldDestroy(world);
    dThreadingFreeImplementation(threading);
  }

  static void nearCallback(void* data, dGeomID a, dGeomID b) {
    auto* self = static_cast<Bare*>(data);
    dBodyID ba = dGeomGetBody(a), bb = dGeomGetBody(b);
    if (!ba && !bb) return;
    if (ba && bb && dAreConnectedExcluding(ba, bb, dJointTypeContact)) return;
    if (ba == bb) return;
    dContact c[4];
    const int n = dCollide(a, b, 4, &c[0].geom, sizeof(dContact));
    const bool wheel = dGeomGetClass(a) == dCylinderClass || dGeomGetClass(b) == dCylinderClass;
    for (int i = 0; i < n; ++i) {
      c[i].surface.mode = dContactApprox1 | dContactSoftERP | dContactSoftCFM;
      c[i].surface.soft_erp = 0.6;
      c[i].surface.soft_cfm = 1e-5;
      c[i].surface.mu = wheel ? 1.0 : 0.0;
      dJointAttach(dJointCreateContact(self->world, self->contacts, &c[i]), ba, bb);
    }
  }
  static void rayCallback(void* data, dGeomID a, dGeomID b) {
    auto* self = static_cast<Bare*>(data);
    dGeomID other = a == self->ray ? b : a;
    dBodyID body = dGeomGetBody(other);
    if (body && (body == self->rayExclude || dAreConnected(body, self->rayExclude))) return;
    dContactGeom c;
    if (dCollide(self->ray, other, 1, &c, sizeof c) == 1 && (!self->hit || c.depth < self->best)) {
      self->hit = true;
      self->best = c.depth;
    }
  }
  double cast(const BareRobot& r, double angle, double length, double z) {
    dVector3 o, d;
    dBodyGetRelPointPos(r.chassis, 0.0375 * std::cos(angle), 0.0375 * std::sin(angle), z, o);
    dBodyVectorToWorld(r.chassis, std::cos(angle), std::sin(angle), 0, d);
    dGeomRaySetLength(ray, length);
    dGeomRaySet(ray, o[0], o[1], o[2], d[0], d[1], d[2]);
    rayExclude = r.chassis;
    hit = false;
    dSpaceCollide2(ray, reinterpret_cast<dGeomID>(space), this, &rayCallback);
    return hit ? best : -1;
  }
  void step() {
    for (auto& r : robots) {
      dJointSetHingeParam(r.hl, dParamVel, 4.0);
      dJointSetHingeParam(r.hr, dParamVel, 5.0);
    }
    dSpaceCollide(space, this, &nearCallback);
    dWorldQuickStep(world, kDt);
    dJointGroupEmpty(contacts);
    static const double ir[8] = {-17, -49, -90, -150, 150, 90, 49, 17};
    std::size_t k = 0;
    for (const auto& r : robots) {
      for (double a : ir) {
        const double d = cast(r, a * M_PI / 180, 0.06, 0);
        const double v = d >= 0 ? 3800 * std::exp(-d / 0.0075) : 0;
        readings[k++] = v + rng.normal(0, 0.05 * v + 5);
      }
      for (int p = 0; p < 32; ++p) readings[k++] = cast(r, (24 - (p + 0.5) * 1.5) * M_PI / 180, 2.0, 0.0125);
      for (int g = 0; g < 3; ++g) readings[k++] = 0.85 + rng.normal(0, 0.01);
    }
  }
};

void BM_Host(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  sim::GetConfig config;
  config.parseString(scenarioXml(n), "bench.xml", ".");
  sim::Simulation s(config.scenario(), sim::RunOptions{"/tmp", 1});
  for (auto _ : state) s.step();
  state.SetItemsProcessed(state.iterations());
  state.counters["robots"] = n;
}

void BM_BareOde(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  Bare bare(n);
  for (auto _ : state) bare.step();
  benchmark::DoNotOptimize(bare.readings.data());
  state.SetItemsProcessed(state.iterations());
  state.counters["robots"] = n;
}

BENCHMARK(BM_Host)->Arg(1)->Arg(10)->Arg(50)->Arg(100)->Arg(200)->MinTime(1.0);
BENCHMARK(BM_BareOde)->Arg(1)->Arg(10)->Arg(50)->Arg(100)->Arg(200)->MinTime(1.0);

// Collects steps/s to print the host/bare ratios after the usual table.
class RatioReporter : public bench::CheckedReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    CheckedReporter::ReportRuns(runs);
    for (const auto& r : runs) {
      const std::string name = r.benchmark_name();
      const auto slash = name.find('/');
      const int n = std::stoi(name.substr(slash + 1));
      // Steps per second of CPU time (the machine may be shared: wall time
      // then counts other programs' work too) and of wall time.
      const bool isHost = name.rfind("BM_Host", 0) == 0;
      (isHost ? host : bare)[n] = 1e9 / r.GetAdjustedCPUTime();  // ns per step
      (isHost ? hostWall : bareWall)[n] = 1e9 / r.GetAdjustedRealTime();
    }
  }
  std::map<int, double> host, bare, hostWall, bareWall;
};

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  RatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  std::printf("\nsteps per CPU second (wall-clock figures in parentheses), dt = %.2f s\n", kDt);
  std::printf("robots      host steps/s   bare ODE steps/s   host time / bare time   host x real time\n");
  for (const auto& [n, h] : reporter.host) {
    const double b = reporter.bare.count(n) ? reporter.bare[n] : 0;
    const double hw = reporter.hostWall[n], bw = reporter.bareWall.count(n) ? reporter.bareWall[n] : 0;
    std::printf("%6d  %8.0f (%7.0f)  %8.0f (%7.0f)  %10.2f (%5.2f)  %10.0f (%6.0f)\n", n, h, hw, b, bw,
                h > 0 ? b / h : 0, hw > 0 ? bw / hw : 0, h * kDt, hw * kDt);
  }
  // Cost per robot and simulated second, relative to 10 robots (1.0 = flat).
  if (reporter.host.count(10)) {
    const double per10 = 1.0 / (reporter.host[10] * 10);
    std::printf("\nhost CPU time per robot-step relative to 10 robots (same density):\n");
    for (const auto& [n, h] : reporter.host)
      if (n > 10) std::printf("%6d robots: %.2f x\n", n, 1.0 / (h * n) / per10);
  }
  benchmark::Shutdown();
  return reporter.exitCode();
}
