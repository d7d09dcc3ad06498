// swarmsim host internals — the rays of the sensors in the ODE world
// (world.h): single rays against the whole space (castRay), batched rays
// against a sensor's candidates (selectRayCandidates, castCandidateRay), and
// the per-tick grid that replaces the candidates while the sensors read
// (buildRayIndex, castIndexedRay).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "world.h"

namespace sim::detail {

namespace {
GeomTag* tagOf(dGeomID g) { return static_cast<GeomTag*>(dGeomGetData(g)); }
}  // namespace

void PhysicsWorld::rayCallback(void* data, dGeomID a, dGeomID b) {
  auto* self = static_cast<PhysicsWorld*>(data);
  dGeomID other = (a == self->ray_) ? b : a;
  const GeomTag* t = tagOf(other);
  if (t->robot >= 0 && t->robot == self->rayExclude_) return;
  dContactGeom c;
  if (dCollide(self->ray_, other, 1, &c, sizeof(dContactGeom)) == 1) {
    if (!self->rayBest_.hit || c.depth < self->rayBest_.distance) {
      self->rayBest_.hit = true;
      self->rayBest_.distance = c.depth;  // for rays, depth = distance from the origin
      self->rayBest_.color = t->color;
      self->rayBest_.robot = t->robot;
    }
  }
}

RayHit PhysicsWorld::castRay(const dVector3 origin, const dVector3 dir, double length, int excludeRobot) {
  dGeomRaySetLength(ray_, length);
  dGeomRaySet(ray_, origin[0], origin[1], origin[2], dir[0], dir[1], dir[2]);
  rayExclude_ = excludeRobot;
  rayBest_ = RayHit{};
  dSpaceCollide2(ray_, reinterpret_cast<dGeomID>(space_), this, &rayCallback);
  return rayBest_;
}

void PhysicsWorld::selectRayCandidates(const double box[6], int excludeRobot) {
  candidatesExclude_ = excludeRobot;
  if (index_.valid) return;  // castIndexedRay finds the geoms itself
  candidates_.clear();
  const int n = dSpaceGetNumGeoms(space_);
  for (int i = 0; i < n; ++i) {  // sequential access is O(1) per geom in ODE spaces
    dGeomID g = dSpaceGetGeom(space_, i);
    const GeomTag* t = tagOf(g);
    if (t->robot >= 0 && t->robot == excludeRobot) continue;
    Candidate c{g, {}};
    dGeomGetAABB(g, c.aabb);
    if (c.aabb[1] < box[0] || c.aabb[0] > box[1] || c.aabb[3] < box[2] || c.aabb[2] > box[3] ||
        c.aabb[5] < box[4] || c.aabb[4] > box[5])
      continue;
    candidates_.push_back(c);
  }
}

void PhysicsWorld::aimRay(const dVector3 origin, const dVector3 dir, double length, double lo[3], double hi[3]) {
  dGeomRaySetLength(ray_, length);
  dGeomRaySet(ray_, origin[0], origin[1], origin[2], dir[0], dir[1], dir[2]);
  for (int k = 0; k < 3; ++k) {
    const double e = origin[k] + length * dir[k];
    lo[k] = std::min<double>(origin[k], e);
    hi[k] = std::max<double>(origin[k], e);
  }
}

RayHit PhysicsWorld::castCandidateRay(const dVector3 origin, const dVector3 dir, double length) {
  if (index_.valid) return castIndexedRay(origin, dir, length);
  double lo[3], hi[3];
  aimRay(origin, dir, length, lo, hi);
  RayHit best;
  for (const auto& c : candidates_) {
    if (c.aabb[1] < lo[0] || c.aabb[0] > hi[0] || c.aabb[3] < lo[1] || c.aabb[2] > hi[1] || c.aabb[5] < lo[2] ||
        c.aabb[4] > hi[2])
      continue;
    dContactGeom contact;
    if (dCollide(ray_, c.geom, 1, &contact, sizeof(dContactGeom)) == 1 &&
        (!best.hit || contact.depth < best.distance)) {
      best.hit = true;
      best.distance = contact.depth;
      best.color = tagOf(c.geom)->color;
      best.robot = tagOf(c.geom)->robot;
    }
  }
  return best;
}

namespace {
// Padding of the cells' registration and of the walk's early stop, m: a hit
// point rounded just outside its geom's bounding box is still found.
constexpr double kIndexSlack = 1e-6;
constexpr double kIndexCell = 0.25;            // m: about one e-puck and its neighbourhood
constexpr std::size_t kMaxCellsPerGeom = 64;  // larger geoms go to the `always` list
}  // namespace

void PhysicsWorld::buildRayIndex() {
  RayIndex& x = index_;
  const int n = dSpaceGetNumGeoms(space_);
  x.geoms.resize(static_cast<std::size_t>(n));
  x.robot.resize(static_cast<std::size_t>(n));
  double lo[2] = {1e300, 1e300}, hi[2] = {-1e300, -1e300};
  for (int i = 0; i < n; ++i) {  // sequential access is O(1) per geom in ODE spaces
    Candidate& c = x.geoms[static_cast<std::size_t>(i)];
    c.geom = dSpaceGetGeom(space_, i);
    dGeomGetAABB(c.geom, c.aabb);
    x.robot[static_cast<std::size_t>(i)] = tagOf(c.geom)->robot;
    for (int k = 0; k < 2; ++k) {
      if (!std::isfinite(c.aabb[2 * k]) || !std::isfinite(c.aabb[2 * k + 1])) continue;
      lo[k] = std::min<double>(lo[k], c.aabb[2 * k]);
      hi[k] = std::max<double>(hi[k], c.aabb[2 * k + 1]);
    }
  }
  if (lo[0] > hi[0] || lo[1] > hi[1]) lo[0] = lo[1] = hi[0] = hi[1] = 0;
  // Cells of kIndexCell, fewer and larger if the arena is huge; a margin of
  // one cell all round.
  x.cell = kIndexCell;
  while ((hi[0] - lo[0]) / x.cell * (hi[1] - lo[1]) / x.cell > 4.0 * n + 1024) x.cell *= 2;
  x.x0 = lo[0] - x.cell;
  x.y0 = lo[1] - x.cell;
  x.nx = static_cast<int>((hi[0] - lo[0]) / x.cell) + 3;
  x.ny = static_cast<int>((hi[1] - lo[1]) / x.cell) + 3;
  auto cellRange = [&](const dReal* aabb, int r[4]) {  // inclusive cell ranges of a box, or false
    for (int k = 0; k < 4; ++k)
      if (!std::isfinite(aabb[k])) return false;
    r[0] = std::clamp(static_cast<int>(std::floor((aabb[0] - kIndexSlack - x.x0) / x.cell)), 0, x.nx - 1);
    r[1] = std::clamp(static_cast<int>(std::floor((aabb[1] + kIndexSlack - x.x0) / x.cell)), 0, x.nx - 1);
    r[2] = std::clamp(static_cast<int>(std::floor((aabb[2] - kIndexSlack - x.y0) / x.cell)), 0, x.ny - 1);
    r[3] = std::clamp(static_cast<int>(std::floor((aabb[3] + kIndexSlack - x.y0) / x.cell)), 0, x.ny - 1);
    return static_cast<std::size_t>(r[1] - r[0] + 1) * static_cast<std::size_t>(r[3] - r[2] + 1) <= kMaxCellsPerGeom;
  };
  // Counting pass, then the fill: within a cell, geoms in the space's order.
  x.always.clear();
  x.cellStart.assign(static_cast<std::size_t>(x.nx) * static_cast<std::size_t>(x.ny) + 1, 0);
  int r[4] = {0, 0, 0, 0};
  for (int i = 0; i < n; ++i) {
    if (!cellRange(x.geoms[static_cast<std::size_t>(i)].aabb, r)) {
      x.always.push_back(i);
      continue;
    }
    for (int cy = r[2]; cy <= r[3]; ++cy)
      for (int cx = r[0]; cx <= r[1]; ++cx) ++x.cellStart[static_cast<std::size_t>(cy * x.nx + cx) + 1];
  }
  for (std::size_t c = 1; c < x.cellStart.size(); ++c) x.cellStart[c] += x.cellStart[c - 1];
  x.cellGeoms.resize(static_cast<std::size_t>(x.cellStart.back()));
  std::vector<int> fill(x.cellStart.begin(), x.cellStart.end() - 1);
  std::size_t nextAlways = 0;
  for (int i = 0; i < n; ++i) {
    if (nextAlways < x.always.size() && x.always[nextAlways] == i) {
      ++nextAlways;
      continue;
    }
    cellRange(x.geoms[static_cast<std::size_t>(i)].aabb, r);
    for (int cy = r[2]; cy <= r[3]; ++cy)
      for (int cx = r[0]; cx <= r[1]; ++cx) x.cellGeoms[static_cast<std::size_t>(fill[cy * x.nx + cx]++)] = i;
  }
  x.seen.assign(static_cast<std::size_t>(n), 0);
  x.stamp = 0;
  x.valid = true;
}

RayHit PhysicsWorld::castIndexedRay(const dVector3 origin, const dVector3 dir, double length) {
  RayIndex& x = index_;
  double lo[3], hi[3];
  aimRay(origin, dir, length, lo, hi);
  if (++x.stamp == 0) {  // wrapped: forget every mark
    std::fill(x.seen.begin(), x.seen.end(), 0);
    x.stamp = 1;
  }
  RayHit best;
  int bestIndex = 0;
  // The same tests as castCandidateRay; of equally near hits the geom first
  // in the space's order wins, as in its loop over the space's order.
  auto test = [&](int i) {
    const auto u = static_cast<std::size_t>(i);
    if (x.seen[u] == x.stamp) return;
    x.seen[u] = x.stamp;
    if (x.robot[u] >= 0 && x.robot[u] == candidatesExclude_) return;
    const Candidate& c = x.geoms[u];
    if (c.aabb[1] < lo[0] || c.aabb[0] > hi[0] || c.aabb[3] < lo[1] || c.aabb[2] > hi[1] || c.aabb[5] < lo[2] ||
        c.aabb[4] > hi[2])
      return;
    dContactGeom contact;
    if (dCollide(ray_, c.geom, 1, &contact, sizeof(dContactGeom)) != 1) return;
    if (!best.hit || contact.depth < best.distance || (contact.depth == best.distance && i < bestIndex)) {
      best.hit = true;
      best.distance = contact.depth;
      best.color = tagOf(c.geom)->color;
      best.robot = x.robot[u];
      bestIndex = i;
    }
  };
  for (int i : x.always) test(i);

  // The cells along the ray's ground track (Amanatides & Woo), in the order
  // the ray passes them, over the part of [0, length] inside the grid.
  const double ox = origin[0] - x.x0, oy = origin[1] - x.y0, dx = dir[0], dy = dir[1];
  const double w = x.nx * x.cell, h = x.ny * x.cell;
  double t0 = 0, t1 = length;
  auto clip = [&](double o, double d, double size) {
    if (d == 0) return o >= 0 && o <= size;
    double a = (0 - o) / d, b = (size - o) / d;
    if (a > b) std::swap(a, b);
    t0 = std::max(t0, a);
    t1 = std::min(t1, b);
    return t0 <= t1;
  };
  if (!clip(ox, dx, w) || !clip(oy, dy, h)) return best;
  int cx = std::clamp(static_cast<int>(std::floor((ox + t0 * dx) / x.cell)), 0, x.nx - 1);
  int cy = std::clamp(static_cast<int>(std::floor((oy + t0 * dy) / x.cell)), 0, x.ny - 1);
  const int stepX = dx > 0 ? 1 : -1, stepY = dy > 0 ? 1 : -1;
  const double inf = std::numeric_limits<double>::infinity();
  double nextX = dx == 0 ? inf : ((cx + (dx > 0 ? 1 : 0)) * x.cell - ox) / dx;
  double nextY = dy == 0 ? inf : ((cy + (dy > 0 ? 1 : 0)) * x.cell - oy) / dy;
  const double deltaX = dx == 0 ? inf : x.cell / std::abs(dx), deltaY = dy == 0 ? inf : x.cell / std::abs(dy);
  while (true) {
    const std::size_t c = static_cast<std::size_t>(cy * x.nx + cx);
    for (int k = x.cellStart[c]; k < x.cellStart[c + 1]; ++k) test(x.cellGeoms[static_cast<std::size_t>(k)]);
    const double next = std::min(nextX, nextY);
    if (next > t1 + kIndexSlack) break;                    // the ray ends in this cell
    if (best.hit && best.distance < next - kIndexSlack) break;  // nothing beyond can be nearer
    if (nextX < nextY) {
      cx += stepX;
      nextX += deltaX;
    } else {
      cy += stepY;
      nextY += deltaY;
    }
    if (cx < 0 || cx >= x.nx || cy < 0 || cy >= x.ny) break;
  }
  return best;
}

}  // namespace sim::detail
