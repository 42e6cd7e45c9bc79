// A uniform grid over the spheres' bounds (about cbrt(N * kDensity) cells a side, shaped to the
// box), each cell listing the spheres whose box overlaps it, walked cell by cell along the ray by
// 3D-DDA (Amanatides & Woo 1987). Spheres are tested with the host's hit_sphere, so hits equal
// the built-in backends' bit for bit. Closest hit: a sphere spanning several cells is tested in
// each with tmax = the best t so far, so testing it again finds nothing new (a small per-ray
// mailbox only saves the repeat); the walk stops once the best t lies before the current cell's
// exit. Immutable after construction: safe from many threads.
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <twintrace/backend.hpp>
#include <vector>

namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr double kDensity = 2.0;  // cells per sphere (about)
constexpr int kMaxCells = 256;    // a side

// The cell walk along one ray, in double (so a far ray's crossings are ordered right): the current
// cell and the t at which the ray leaves it per axis.
struct Walk {
  double org[3], dir[3];
  int cell[3], step[3];
  double next[3];  // t of the next boundary per axis (infinity when the ray is parallel to it)
  double exit() const { return std::min(next[0], std::min(next[1], next[2])); }
};

class Grid final : public twintrace::Backend {
 public:
  explicit Grid(const tt_scene& scene) : Backend(scene) {
    if (sphereCount() == 0) return;
    bounds();
    resolution();
    fill();
  }

  bool intersect(const tt_ray& ray, tt_hit& hit) const override {
    tt_hit best{ray.tmax, UINT32_MAX};
    walk(ray, [&](const uint32_t* first, const uint32_t* last, double cellExit, Mailbox& seen) {
      for (const uint32_t* i = first; i != last; ++i) {
        if (seen.tested(*i)) continue;
        const float t = hitSphere(*i, ray, ray.tmin, best.t);
        if (t < best.t) best = tt_hit{t, *i};
      }
      return best.sphere != UINT32_MAX && best.t < cellExit;  // nothing nearer lies further on
    });
    if (best.sphere == UINT32_MAX) return false;
    hit = best;
    return true;
  }

  bool occluded(const tt_ray& ray) const override {
    bool blocked = false;
    walk(ray, [&](const uint32_t* first, const uint32_t* last, double, Mailbox& seen) {
      for (const uint32_t* i = first; i != last && !blocked; ++i)
        blocked = sphere(*i).casts_shadow && !seen.tested(*i) &&
                  hitSphere(*i, ray, ray.tmin, ray.tmax) < kInf;
      return blocked;
    });
    return blocked;
  }

 private:
  // The last spheres tested on this ray (a repeat would give the same answer: only time saved).
  struct Mailbox {
    std::array<uint32_t, 8> ids;
    unsigned next = 0;
    Mailbox() { ids.fill(UINT32_MAX); }
    bool tested(uint32_t id) {
      for (uint32_t s : ids)
        if (s == id) return true;
      ids[next++ % ids.size()] = id;
      return false;
    }
  };

  void bounds() {
    for (int a = 0; a < 3; ++a) lo_[a] = kInf, hi_[a] = -kInf;  // float bounds, kept in double
    for (uint32_t i = 0; i < sphereCount(); ++i)
      for (int a = 0; a < 3; ++a) {
        const tt_sphere& s = sphere(i);
        lo_[a] = std::min(lo_[a], double(s.center[a]) - s.radius);
        hi_[a] = std::max(hi_[a], double(s.center[a]) + s.radius);
      }
    for (int a = 0; a < 3; ++a) {  // a little room, so no sphere touches the outer faces
      const double pad = 1e-4 * std::max(hi_[a] - lo_[a], 1.0);
      lo_[a] -= pad, hi_[a] += pad;
    }
  }

  void resolution() {
    const double ex = hi_[0] - lo_[0], ey = hi_[1] - lo_[1], ez = hi_[2] - lo_[2];
    const double perLength = std::cbrt(kDensity * double(sphereCount()) / (ex * ey * ez));
    for (int a = 0; a < 3; ++a) {
      const double cells = std::isfinite(perLength) ? (hi_[a] - lo_[a]) * perLength : 1.0;
      n_[a] = int(std::clamp(cells, 1.0, double(kMaxCells)));
      size_[a] = (hi_[a] - lo_[a]) / double(n_[a]);
    }
  }

  int cellOf(int axis, double x) const {
    const double c = std::floor((x - lo_[axis]) / size_[axis]);
    return int(std::clamp(c, 0.0, double(n_[axis] - 1)));
  }
  size_t index(int x, int y, int z) const {
    return (size_t(z) * size_t(n_[1]) + size_t(y)) * size_t(n_[0]) + size_t(x);
  }

  // Each sphere into every cell its (slightly grown) box overlaps: counted, then placed.
  void fill() {
    start_.assign(size_t(n_[0]) * size_t(n_[1]) * size_t(n_[2]) + 1, 0);
    for (int pass = 0; pass < 2; ++pass) {
      std::vector<uint32_t> at(start_.begin(), start_.end() - 1);
      if (pass == 1) items_.resize(start_.back());
      for (uint32_t i = 0; i < sphereCount(); ++i) {
        int a[3], b[3];
        span(sphere(i), a, b);
        for (int z = a[2]; z <= b[2]; ++z)
          for (int y = a[1]; y <= b[1]; ++y)
            for (int x = a[0]; x <= b[0]; ++x) {
              if (pass == 0)
                ++start_[index(x, y, z) + 1];
              else
                items_[at[index(x, y, z)]++] = i;
            }
      }
      if (pass == 0)
        for (size_t c = 1; c < start_.size(); ++c) start_[c] += start_[c - 1];
    }
  }

  void span(const tt_sphere& s, int* a, int* b) const {
    for (int k = 0; k < 3; ++k) {
      const double grow = 1e-4 * size_[k] + 1e-6 * std::fabs(s.center[k]);
      a[k] = cellOf(k, s.center[k] - s.radius - grow);
      b[k] = cellOf(k, s.center[k] + s.radius + grow);
    }
  }

  // The ray's t interval inside the grid's box, clipped to (tmin, tmax); false if empty.
  bool clip(const Walk& w, double& t0, double& t1) const {
    for (int a = 0; a < 3; ++a) {
      if (w.step[a] == 0) {
        if (w.org[a] < lo_[a] || w.org[a] > hi_[a]) return false;
        continue;
      }
      double near = (lo_[a] - w.org[a]) / w.dir[a], far = (hi_[a] - w.org[a]) / w.dir[a];
      if (near > far) std::swap(near, far);
      t0 = std::max(t0, near), t1 = std::min(t1, far);
    }
    return t0 <= t1;
  }

  double boundary(const Walk& w, int a) const {
    if (w.step[a] == 0) return std::numeric_limits<double>::infinity();
    const int face = w.cell[a] + (w.step[a] > 0 ? 1 : 0);
    return (lo_[a] + double(face) * size_[a] - w.org[a]) / w.dir[a];
  }

  // The walk's start: the cell holding the point at t0, the first boundary per axis.
  bool start(const tt_ray& r, Walk& w, double& t1) const {
    for (int a = 0; a < 3; ++a) {
      w.org[a] = r.org[a], w.dir[a] = r.dir[a];
      w.step[a] = r.dir[a] > 0.0f ? 1 : r.dir[a] < 0.0f ? -1 : 0;
    }
    double t0 = std::max(double(r.tmin), 0.0);
    t1 = r.tmax;
    if (!clip(w, t0, t1)) return false;
    for (int a = 0; a < 3; ++a) w.cell[a] = cellOf(a, w.org[a] + t0 * w.dir[a]);
    for (int a = 0; a < 3; ++a) w.next[a] = boundary(w, a);
    return true;
  }

  // Calls visit(first, last, cellExit, mailbox) for each cell the ray crosses, in order, until
  // it returns true, the ray leaves the grid or passes t1.
  template <class Visit>
  void walk(const tt_ray& r, Visit&& visit) const {
    Walk w;
    double t1;
    if (items_.empty() || !start(r, w, t1)) return;
    Mailbox seen;
    for (;;) {
      const size_t c = index(w.cell[0], w.cell[1], w.cell[2]);
      const double cellExit = w.exit();
      if (visit(items_.data() + start_[c], items_.data() + start_[c + 1], cellExit, seen)) return;
      if (cellExit > t1) return;
      const int a = w.next[0] <= w.next[1] ? (w.next[0] <= w.next[2] ? 0 : 2)
                                           : (w.next[1] <= w.next[2] ? 1 : 2);
      w.cell[a] += w.step[a];
#ifdef GRID_PLANTED_BUG
      w.cell[a] += w.step[a];  // the planted bug: one cell too far, skipping one
#endif
      if (w.cell[a] < 0 || w.cell[a] >= n_[a]) return;
      w.next[a] = boundary(w, a);
    }
  }

  double lo_[3] = {}, hi_[3] = {}, size_[3] = {1, 1, 1};
  int n_[3] = {1, 1, 1};
  std::vector<uint32_t> start_;  // cell c's spheres: items_[start_[c] .. start_[c + 1])
  std::vector<uint32_t> items_;
};

}  // namespace

TWINTRACE_BACKEND(Grid, "grid",
                  "a uniform grid over the spheres walked by 3D-DDA (examples/grid_backend)")
