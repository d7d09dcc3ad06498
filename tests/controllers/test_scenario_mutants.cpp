// Broken scenario files, as users break them: every shipped scenario, cut
// short, with a span deleted, a line doubled, a stray character, or an
// attribute value replaced by something wrong ("", "-1", "nan", "1e308",
// "abc", a huge count, ...). Each mutant must either load and run a few steps,
// or fail with an annevo::UserError that names the file — never crash, hang,
// or throw anything else (DESIGN.md, "Bad input").
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <filesystem>
#include <string>
#include <vector>

#include "annevo/error.h"
#include "annevo/rng.h"
#include "controller_test_util.h"

namespace {

namespace fs = std::filesystem;

const std::array<const char*, 12> kBadValues = {"",    "-1",  "0",        "nan", "inf",  "1e308",
                                                "abc", "1.5", "99999999", "-0",  "true", "  7 "};

// One mutation of `text`; `what` says which (for the failure message).
std::string mutate(const std::string& text, annevo::Rng& rng, std::string& what) {
  std::string t = text;
  switch (rng.index(5)) {
    case 0: {  // cut short
      const std::size_t at = rng.index(t.size());
      what = "cut at byte " + std::to_string(at);
      t.resize(at);
      break;
    }
    case 1: {  // a span deleted
      const std::size_t at = rng.index(t.size()), n = 1 + rng.index(20);
      what = "bytes " + std::to_string(at) + "+" + std::to_string(n) + " deleted";
      t.erase(at, n);
      break;
    }
    case 2: {  // a line doubled
      std::vector<std::size_t> starts = {0};
      for (std::size_t i = 0; i + 1 < t.size(); ++i)
        if (t[i] == '\n') starts.push_back(i + 1);
      const std::size_t k = rng.index(starts.size());
      const std::size_t end = k + 1 < starts.size() ? starts[k + 1] : t.size();
      what = "line " + std::to_string(k + 1) + " doubled";
      t.insert(starts[k], t.substr(starts[k], end - starts[k]));
      break;
    }
    case 3: {  // a stray character
      const std::size_t at = rng.index(t.size());
      const char c = "<>\"=/&x9 "[rng.index(9)];
      what = std::string("'") + c + "' inserted at byte " + std::to_string(at);
      t.insert(at, 1, c);
      break;
    }
    default: {                                                  // an attribute value replaced
      std::vector<std::pair<std::size_t, std::size_t>> values;  // [begin, end) inside the quotes
      for (std::size_t i = t.find("=\""); i != std::string::npos; i = t.find("=\"", i + 2)) {
        const std::size_t end = t.find('"', i + 2);
        if (end == std::string::npos) break;
        values.emplace_back(i + 2, end);
      }
      if (values.empty()) return t;
      const auto [b, e] = values[rng.index(values.size())];
      const std::string bad = kBadValues[rng.index(kBadValues.size())];
      what = "value \"" + t.substr(b, e - b) + "\" replaced by \"" + bad + "\"";
      t.replace(b, e - b, bad);
      break;
    }
  }
  return t;
}

TEST(ScenarioMutants, EveryBrokenShippedScenarioLoadsOrFailsWithAUserErrorNamingTheFile) {
  const fs::path dir = fs::path(ANNEVO_SOURCE_DIR) / "scenarios";
  std::vector<fs::path> files;
  // Not the generated swarm_N.xml (scripts/make_swarm_scenario.py): one robot
  // and one controller repeated N times, whose mutants would build N robots
  // each to test the same lines as the other files.
  auto generated = [](const std::string& stem) {
    return stem.size() > 6 && stem.rfind("swarm_", 0) == 0 &&
           stem.find_first_not_of("0123456789", 6) == std::string::npos;
  };
  for (const fs::directory_entry& e : fs::directory_iterator(dir))
    if (e.path().extension() == ".xml" && !generated(e.path().stem().string())) files.push_back(e.path());
  std::sort(files.begin(), files.end());
  ASSERT_GE(files.size(), 5u);
  const std::string out = ctest::freshDir("mutants");
  std::size_t rejected = 0, loaded = 0;
  for (std::size_t f = 0; f < files.size(); ++f) {
    const std::string text = ctest::readFile(files[f].string());
    const std::string name = files[f].filename().string();
    annevo::Rng rng(annevo::deriveSeed(2026, {f}));
    for (int k = 0; k < 150; ++k) {
      std::string what;
      const std::string mutant = mutate(text, rng, what);
      SCOPED_TRACE(name + ": " + what);
      try {
        sim::GetConfig config;
        config.parseString(mutant, files[f].string(), dir.string());
        sim::Simulation s(config.scenario(), sim::RunOptions{out, 1});
        s.run(50);
        s.finish();
        ++loaded;
      } catch (const annevo::UserError& e) {
        ++rejected;
        EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
      } catch (const std::exception& e) {
        ADD_FAILURE() << "not a UserError: " << e.what();
      }
    }
  }
  // The mutations are not all harmless: most of them break the file.
  EXPECT_GT(rejected, loaded / 2) << rejected << " rejected, " << loaded << " loaded";
}

}  // namespace
