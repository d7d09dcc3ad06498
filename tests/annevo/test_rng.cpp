// annevo::Rng (include/annevo/rng.h): a run's randomness is a function of its
// seed alone.
#include <gtest/gtest.h>

#include <vector>

#include "annevo/rng.h"

namespace {

std::vector<double> normals(annevo::Rng& rng, int n) {
  std::vector<double> out;
  for (int i = 0; i < n; ++i) out.push_back(rng.normal());
  return out;
}

TEST(Rng, ReseedingGivesTheSequenceOfAFreshGeneratorEvenAfterAnOddNumberOfNormals) {
  annevo::Rng fresh(42);
  const std::vector<double> expected = normals(fresh, 5);

  annevo::Rng reused(7);
  normals(reused, 3);  // the polar method leaves the third pair's second normal cached
  reused.reseed(42);
  EXPECT_EQ(normals(reused, 5), expected);
}

TEST(Rng, TheSameSeedGivesTheSameBitsAndAnotherSeedOthers) {
  annevo::Rng a(1), b(1), c(2);
  for (int i = 0; i < 100; ++i) {
    const auto x = a();
    EXPECT_EQ(x, b());
    EXPECT_NE(x, c());
  }
}

}  // namespace
