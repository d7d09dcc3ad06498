// Physical values ODE can handle (docs/scenario-format.md, "Physical ranges")
// and ODE's own failures: a value outside the ranges is refused with file and
// line before ODE sees it; what ODE still reports (dError, dDebug: an
// internal assertion) becomes a UserError naming the scenario file instead of
// an abort, and its messages are warnings on stderr.
#include <gtest/gtest.h>
#include <ode/ode.h>
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "../shell_quote.h"
#include "annevo/error.h"
#include "sim_test_util.h"
#include "world.h"

namespace fs = std::filesystem;

namespace {

using simtest::failure;

std::string withBody(const std::string& body) {
  return "<Scenario>\n<Map width=\"1\" length=\"1\">\n" + body +
         "\n</Map>\n<Robot name=\"r0\" x=\"-0.3\"/>\n</Scenario>";
}

bool has(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

}  // namespace

TEST(PhysicalRanges, AMovableBodyTooLightForOdeIsRefusedWithFileAndLine) {
  // 1e-300 kg aborted inside ODE before ("!bSafeNormalize4Fault", exit 134).
  for (const std::string& body :
       {std::string("<Sphere name=\"dust\" x=\"0.3\" radius=\"1e-4\" mass=\"1e-300\"/>"),
        std::string("<Box name=\"chip\" x=\"0.3\" sx=\"1e-4\" sy=\"1e-4\" sz=\"1e-4\" mass=\"1e-9\"/>"),
        std::string("<Cylinder name=\"pin\" x=\"0.3\" radius=\"0.01\" height=\"0.01\" mass=\"5e-7\"/>")}) {
    SCOPED_TRACE(body);
    const std::string e = failure(withBody(body));
    EXPECT_TRUE(has(e, "inline.xml:3:")) << e;
    EXPECT_TRUE(has(e, "expected 0 (fixed) or a mass in [1e-06, 1000000] kg")) << e;
  }
  // The bounds themselves are accepted, and run.
  auto s =
      simtest::make(withBody("<Sphere name=\"dust\" x=\"0.3\" radius=\"1e-4\" mass=\"1e-6\"/>"
                             "<Box name=\"rock\" x=\"0.2\" sx=\"1e-4\" sy=\"1e-4\" sz=\"1e-4\" mass=\"1e6\"/>"));
  s->run(200);
}

TEST(PhysicalRanges, SwarmsimExitsWithAUserErrorNotAnAbort) {
  const fs::path dir = fs::temp_directory_path() / ("annevo_physics_" + std::to_string(getpid()));
  fs::create_directories(dir);
  const fs::path file = dir / "dust.xml";
  std::ofstream(file) << withBody("<Sphere name=\"dust\" x=\"0.3\" radius=\"1e-4\" mass=\"1e-300\"/>");
  const std::string cmd = std::string(SWARMSIM_EXE) + " " + test_util::shellQuote(file.string()) +
                          " --steps 100 --output " + test_util::shellQuote((dir / "out").string()) + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  char buf[512];
  while (p && std::fgets(buf, sizeof buf, p)) out += buf;
  const int status = pclose(p);
  ASSERT_TRUE(WIFEXITED(status)) << out;
  EXPECT_EQ(WEXITSTATUS(status), 2) << out;
  EXPECT_TRUE(has(out, file.string() + ":3:")) << out;
  EXPECT_FALSE(has(out, "ODE INTERNAL ERROR")) << out;
}

TEST(PhysicalRanges, OdeFailuresBecomeUserErrorsNamingTheScenario) {
  sim::detail::ensureOdeThread();
  const std::string file = "arena.xml";
  const sim::detail::OdeFileScope scope(file);
  // A real ODE check: dBodySetMass asserts dMassCheck (a negative mass here).
  dWorldID world = dWorldCreate();
  dBodyID body = dBodyCreate(world);
  dMass bad;
  dMassSetZero(&bad);
  bad.mass = -1;
  try {
    dBodySetMass(body, &bad);
    ADD_FAILURE() << "ODE accepted a negative mass";
  } catch (const annevo::UserError& e) {
    EXPECT_EQ(e.file(), file);
    EXPECT_TRUE(has(e.what(), "arena.xml: the physics engine (ODE) failed (internal error")) << e.what();
    EXPECT_TRUE(has(e.what(), "Physical ranges")) << e.what();
  }
  dWorldDestroy(world);
  // dError and dDebug as ODE calls them.
  try {
    dError(7, "bad value %d", 42);
    ADD_FAILURE();
  } catch (const annevo::UserError& e) {
    EXPECT_TRUE(has(e.what(), "arena.xml: the physics engine (ODE) failed (error 7: bad value 42)")) << e.what();
  }
  EXPECT_THROW(dDebug(1, "assertion \"%s\" failed", "!bSafeNormalize4Fault"), annevo::UserError);
  // Messages are warnings: the run goes on.
  testing::internal::CaptureStderr();
  dMessage(3, "LCP internal error, s <= 0 (s=%.4e)", -1.0);
  const std::string err = testing::internal::GetCapturedStderr();
  EXPECT_TRUE(has(err, "arena.xml: ODE warning 3: LCP internal error")) << err;
}
