// The per-tick ray index of PhysicsWorld (world.h): with it, a ray finds the
// same hit — hit or not, distance and colour to the last bit — as the scan
// over every body it replaces, whatever the ray's length and direction.
#include <gtest/gtest.h>

#include <cmath>

#include "annevo/rng.h"
#include "world.h"

namespace {

using sim::detail::PhysicsWorld;
using sim::detail::RayHit;

// A 6 m x 6 m walled arena with 400 bodies: small and large cylinders,
// spheres and boxes at random poses, some touching, some stacked, one box
// longer than the index's cells allow (it goes to the list tested by every ray).
std::unique_ptr<PhysicsWorld> crowdedWorld(annevo::Rng& rng) {
  sim::WorldSpec world;
  sim::MapSpec map;
  map.width = map.length = 6.0;
  auto w = std::make_unique<PhysicsWorld>(world, map);
  for (int i = 0; i < 400; ++i) {
    sim::ObjectSpec o;
    o.shape = static_cast<sim::ObjectSpec::Shape>(i % 3);
    o.position = {rng.uniform(-2.9, 2.9), rng.uniform(-2.9, 2.9), rng.uniform(0.0, 0.1)};
    o.yaw = rng.uniform(-3.1, 3.1);
    o.radius = rng.uniform(0.005, 0.2);
    o.height = rng.uniform(0.01, 0.2);
    o.size = {rng.uniform(0.01, 0.4), rng.uniform(0.01, 0.4), rng.uniform(0.01, 0.2)};
    o.color = {rng.uniform(0, 1), rng.uniform(0, 1), rng.uniform(0, 1)};
    o.solid = i % 7 != 0;
    w->addObject(o);
  }
  sim::ObjectSpec bar;
  bar.shape = sim::ObjectSpec::Shape::Box;
  bar.position = {0, 0.5, 0.05};
  bar.size = {5.0, 0.02, 0.1};
  w->addObject(bar);
  return w;
}

RayHit scan(PhysicsWorld& w, const dVector3 o, const dVector3 d, double length) {
  const double box[6] = {-1e9, 1e9, -1e9, 1e9, -1e9, 1e9};
  w.selectRayCandidates(box, -1);
  return w.castCandidateRay(o, d, length);
}

TEST(RayIndex, EveryRayHitsWhatTheScanOverAllBodiesHits) {
  annevo::Rng rng(11);
  auto w = crowdedWorld(rng);
  w->step(0.01);  // bodies in their resting AABBs
  int hits = 0, rays = 0;
  for (int i = 0; i < 20000; ++i) {
    dVector3 o = {rng.uniform(-3.2, 3.2), rng.uniform(-3.2, 3.2), rng.uniform(0.001, 0.15)};
    double a = rng.uniform(-M_PI, M_PI), e = rng.uniform(-0.3, 0.3);
    if (i % 10 == 0) a = (i / 10 % 4) * M_PI / 2;  // along the grid's axes
    if (i % 10 == 1) e = 0;                        // horizontal, as sensors cast them
    if (i % 97 == 0) e = -M_PI / 2;                // straight down
    dVector3 d = {std::cos(e) * std::cos(a), std::cos(e) * std::sin(a), std::sin(e)};
    const double length = i % 3 == 0 ? rng.uniform(0.01, 0.1) : rng.uniform(0.1, 8.0);
    const RayHit want = scan(*w, o, d, length);
    w->buildRayIndex();
    const RayHit got = scan(*w, o, d, length);
    w->dropRayIndex();
    ASSERT_EQ(got.hit, want.hit) << "ray " << i;
    if (want.hit) {
      ASSERT_EQ(got.distance, want.distance) << "ray " << i;
      ASSERT_EQ(got.color.r, want.color.r) << "ray " << i;
      ASSERT_EQ(got.color.g, want.color.g) << "ray " << i;
      ++hits;
    }
    ++rays;
  }
  // Both kinds were exercised.
  EXPECT_GT(hits, rays / 4);
  EXPECT_LT(hits, rays);
}

TEST(RayIndex, OfTwoEquallyNearBodiesTheFirstInTheSpaceWinsAsInTheScan) {
  sim::WorldSpec world;
  sim::MapSpec map;
  auto w = std::make_unique<PhysicsWorld>(world, map);
  for (double red : {1.0, 0.0}) {  // the same box twice, red first, then black
    sim::ObjectSpec o;
    o.shape = sim::ObjectSpec::Shape::Box;
    o.position = {0.2, 0, 0.05};
    o.size = {0.1, 0.1, 0.1};
    o.color = {red, 0, 0};
    w->addObject(o);
  }
  const dVector3 origin = {-0.3, 0, 0.05}, dir = {1, 0, 0};
  const RayHit want = scan(*w, origin, dir, 1.0);
  w->buildRayIndex();
  const RayHit got = scan(*w, origin, dir, 1.0);
  ASSERT_TRUE(want.hit);
  ASSERT_TRUE(got.hit);
  EXPECT_EQ(got.distance, want.distance);
  EXPECT_EQ(got.color, want.color);
}

}  // namespace
