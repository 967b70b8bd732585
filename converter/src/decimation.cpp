#include "decimation.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <exception>
#include <limits>
#include <thread>
#include <utility>

#include "parallel.h"
#include "work_crew.h"
#include "worker_limit.h"

namespace texmesh {
namespace {

using Vec3 = std::array<double, 3>;
Vec3 sub(const Vec3& a, const Vec3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
Vec3 cross(const Vec3& a, const Vec3& b) { return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]}; }
double dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

// Garland-Heckbert quadric: the weighted sum of squared distances to a set of planes.
struct Quadric {
  double a2 = 0, ab = 0, ac = 0, ad = 0, b2 = 0, bc = 0, bd = 0, c2 = 0, cd = 0, d2 = 0, weight = 0;
  void add_plane(const Vec3& n, double d, double w) {
    a2 += w * n[0] * n[0], ab += w * n[0] * n[1], ac += w * n[0] * n[2], ad += w * n[0] * d;
    b2 += w * n[1] * n[1], bc += w * n[1] * n[2], bd += w * n[1] * d;
    c2 += w * n[2] * n[2], cd += w * n[2] * d, d2 += w * d * d;
    weight += w;
  }
  void operator+=(const Quadric& o) {
    a2 += o.a2, ab += o.ab, ac += o.ac, ad += o.ad, b2 += o.b2, bc += o.bc, bd += o.bd, c2 += o.c2, cd += o.cd, d2 += o.d2;
    weight += o.weight;
  }
  // Mean squared distance of p to the planes.
  double mean_error(const Vec3& p) const {
    const double x = p[0], y = p[1], z = p[2];
    const double e = a2 * x * x + 2 * ab * x * y + 2 * ac * x * z + 2 * ad * x + b2 * y * y + 2 * bc * y * z + 2 * bd * y +
                     c2 * z * z + 2 * cd * z + d2;
    return weight > 0 ? std::max(0.0, e) / weight : 0;
  }
};

constexpr double kInfinity = std::numeric_limits<double>::infinity();
constexpr std::uint32_t kNone = 0xFFFFFFFFu;

// A removal: its cost, the neighbour it goes into and how v's copies map onto u's.
struct Candidate {
  double cost = kInfinity;
  std::uint32_t target = kNone;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> remap;  // v's mesh vertex -> u's mesh vertex
};

// What one worker writes besides the mesh's state: its scratch lists, the cheapest removal it deferred
// and the triangles it removed, merged by the pass when the worker's share ends.
struct Worker {
  std::vector<std::uint32_t> nv, nu, shared, opposite;
  std::vector<std::array<std::uint32_t, 3>> u_faces;  // check(): u's triangles' corners, each sorted
  std::vector<std::uint64_t> touched;
  std::vector<std::pair<double, std::uint32_t>> by_cost;
  Candidate best;
  double cheapest_deferred = kInfinity;
  std::size_t removed = 0;  // triangles
};

class Decimator {
 public:
  Decimator(const TriangleMesh& mesh, const SurfaceTopology& s, const DecimationOptions& o) : mesh_(mesh), s_(s), o_(o) {
    std::vector<std::array<std::uint32_t, 4>> all;  // (prim, a, b, c) in mesh triangle order
    all.reserve(mesh.triangleCount());
    for (std::uint32_t p = 0; p < mesh.primitives.size(); ++p)
      for (std::size_t i = 0; i + 2 < mesh.primitives[p].indices.size(); i += 3)
        all.push_back({p, mesh.primitives[p].indices[i], mesh.primitives[p].indices[i + 1], mesh.primitives[p].indices[i + 2]});
    const std::size_t nv = s.vertexCount();
    number_by_first_use();
    incident_.resize(nv);
    quadric_.resize(nv);
    {
      std::vector<std::uint32_t> incident_count(nv, 0);  // one allocation per list, not one per doubling
      for (std::uint32_t mt : s.meshTriangle)
        for (int k = 1; k < 4; ++k) ++incident_count[surface(all[mt][std::size_t(k)])];
      for (std::size_t v = 0; v < nv; ++v) incident_[v].reserve(incident_count[v]);
    }
    tri_.reserve(s.meshTriangle.size());
    corners_.reserve(s.meshTriangle.size());
    prim_.reserve(s.meshTriangle.size());
    for (std::uint32_t mt : s.meshTriangle) {
      const auto& t = all[mt];
      const auto id = static_cast<std::uint32_t>(tri_.size());
      tri_.push_back({t[1], t[2], t[3]});
      corners_.push_back({surface(t[1]), surface(t[2]), surface(t[3])});
      prim_.push_back(t[0]);
      for (std::uint32_t sv : corners_.back()) incident_[sv].push_back(id);
    }
    tri_alive_.assign(tri_.size(), 1);
    alive_tris_ = tri_.size();
    alive_.assign(nv, 1);
    cost_.assign(nv, kInfinity);
    dirty_.assign(nv, 1);
    cheapest_.assign(nv, kInfinity);
    cheapest_to_.assign(nv, kNone);
    refcount_.assign(mesh.vertexCount(), 0);
    for (const auto& t : tri_)
      for (std::uint32_t a : t) ++refcount_[a];
    last_use_.assign(mesh.vertexCount(), 0);
    uv_orientations_.assign(mesh.vertexCount(), 0);
    if (!mesh.texcoords.empty())
      for (const auto& t : tri_) {
        const double a = uv_area(t[0], t[1], t[2]);
        for (std::uint32_t v : t) uv_orientations_[v] |= a > 0 ? 1 : (a < 0 ? 2 : 0);
      }
    build_quadrics();
    look_at_every_vertex();
    cut_into_slabs();
  }

  // The decimator's number of surface vertex sv.
  std::uint32_t inner(std::uint32_t sv) const { return inner_[sv]; }
  std::size_t alive_triangles() const { return alive_tris_; }
  std::size_t initial_triangles() const { return tri_.size(); }

  // Whether a pass could still remove v: once dead (or never removable), it never is again.
  bool removable(std::uint32_t v) const { return alive_[v] && !non_manifold_[v]; }

  // Tries to remove v under `bound`; returns true when it did. `when` orders the removal among all
  // others (the passes' positions, increasing): the mesh vertices it frees get it as their last use.
  bool try_remove(std::uint32_t v, double bound, std::uint64_t when, Worker& w) {
    if (!removable(v)) return false;
    if (dirty_[v] || cost_[v] <= bound) {
      evaluate(v, bound, w);
      cost_[v] = w.best.cost;
      dirty_[v] = 0;
      if (w.best.target != kNone && w.best.cost <= bound) {
        collapse(v, w.best, when, w);
        return true;
      }
    }
    w.cheapest_deferred = std::min(w.cheapest_deferred, cost_[v]);
    return false;
  }

  // The slab v lies in, and whether a removal of v could reach another slab's vertices (see decimate()).
  std::uint8_t slab(std::uint32_t v) const { return slab_[v]; }
  bool on_slab_border(std::uint32_t v) const { return slab_border_[v]; }
  std::uint8_t slab_count() const { return slab_count_; }

  // Takes what a worker removed into the mesh's count.
  void settle(Worker& w) {
    alive_tris_ -= w.removed;
    w.removed = 0;
  }

  // A pass visits the vertices in rank order, far apart in memory. Two looks ahead hide most of the
  // waits: far ahead, a vertex's cost and its list of triangles; nearer, for a vertex the pass will
  // evaluate, its quadric and its triangles' corners. (A third look, at the corners' positions, gained
  // nothing measurable.)
  void prefetch_far(std::uint32_t v) const {
    __builtin_prefetch(&cost_[v]);
    __builtin_prefetch(&incident_[v]);
  }
  void prefetch_ring(std::uint32_t v, double bound) const {
    if (!alive_[v] || !(dirty_[v] || cost_[v] <= bound)) return;
    __builtin_prefetch(&quadric_[v]);
    __builtin_prefetch(&quadric_[v].weight);  // 88 bytes: mostly across two cache lines
    for (std::uint32_t t : incident_[v]) __builtin_prefetch(&corners_[t]);
  }

  // The alive triangles per primitive, in mesh vertex indices.
  DecimatedLevel snapshot(double target, double bound) const {
    DecimatedLevel level;
    level.target = target;
    level.boundReached = bound;
    level.indices.resize(mesh_.primitives.size());
    for (std::size_t t = 0; t < tri_.size(); ++t) {
      if (!tri_alive_[t]) continue;
      auto& idx = level.indices[prim_[t]];
      idx.insert(idx.end(), tri_[t].begin(), tri_[t].end());
      ++level.triangles;
    }
    return level;
  }

  void mark_used(std::vector<std::uint32_t>& levels_used, std::uint32_t level) const {
    for (std::size_t a = 0; a < refcount_.size(); ++a)
      if (refcount_[a] > 0) levels_used[a] = level;
  }

  std::vector<std::uint64_t> last_use() const {
    std::vector<std::uint64_t> out = last_use_;  // 0: freed by no removal (never used)
    for (std::size_t a = 0; a < refcount_.size(); ++a)
      if (refcount_[a] > 0) out[a] = std::numeric_limits<std::uint64_t>::max();
    return out;
  }

 private:

  std::uint32_t surface(std::uint32_t mesh_vertex) const { return surface_of_[mesh_vertex]; }
  Vec3 position(std::uint32_t mesh_vertex) const {
    const float* p = &mesh_.positions[3 * std::size_t(mesh_vertex)];
    return {p[0], p[1], p[2]};
  }
  Vec3 surface_position(std::uint32_t sv) const {
    const float* p = &positions_[3 * std::size_t(sv)];
    return {p[0], p[1], p[2]};
  }
  double uv_area(std::uint32_t a, std::uint32_t b, std::uint32_t c) const {
    const float* t = mesh_.texcoords.data();
    return (double(t[2 * b]) - t[2 * a]) * (double(t[2 * c + 1]) - t[2 * a + 1]) -
           (double(t[2 * b + 1]) - t[2 * a + 1]) * (double(t[2 * c]) - t[2 * a]);
  }

  // The decimator numbers the surface's vertices by first use (first_use_order): a one-ring's entries
  // share cache lines. Nothing else changes: ties are still broken in the surface's order.
  void number_by_first_use() {
    const std::size_t nv = s_.vertexCount();
    outer_ = first_use_order(s_);
    inner_.resize(nv);
    for (std::size_t i = 0; i < nv; ++i) inner_[outer_[i]] = static_cast<std::uint32_t>(i);
    surface_of_.resize(s_.surfaceOf.size());
    for (std::size_t mv = 0; mv < surface_of_.size(); ++mv) surface_of_[mv] = inner_[s_.surfaceOf[mv]];
    positions_.resize(3 * nv);
    normals_.resize(3 * nv);
    boundary_.resize(nv);
    non_manifold_.resize(nv);
    for (std::size_t i = 0; i < nv; ++i) {
      const std::size_t sv = outer_[i];
      for (std::size_t d = 0; d < 3; ++d) positions_[3 * i + d] = s_.positions[3 * sv + d], normals_[3 * i + d] = s_.normals[3 * sv + d];
      boundary_[i] = s_.boundary[sv];
      non_manifold_[i] = s_.nonManifold[sv];
    }
  }

  void build_quadrics() {
    for (const auto& t : tri_) {
      const Vec3 p0 = position(t[0]), p1 = position(t[1]), p2 = position(t[2]);
      Vec3 n = cross(sub(p1, p0), sub(p2, p0));
      const double len = std::sqrt(dot(n, n));
      if (len <= 0) continue;
      n = {n[0] / len, n[1] / len, n[2] / len};
      const double area = len / 2;
      for (int k = 0; k < 3; ++k) quadric_[surface(t[std::size_t(k)])].add_plane(n, -dot(n, p0), area);
    }
    // Boundary edges get a plane through them, perpendicular to their face, weighted heavily: the
    // outline of an open scan is its silhouette and must stay where it is.
    // An edge is on the boundary when one triangle alone has its two ends (the surface has no triangle
    // with two corners at one place, so a triangle has each edge once), and then both ends are boundary
    // vertices; the planes are added in triangle order.
    auto on_boundary = [&](std::uint32_t a, std::uint32_t b) {
      if (!boundary_[a] || !boundary_[b]) return false;
      int triangles = 0;
      for (std::uint32_t t : incident_[a]) triangles += corner_of(t, b) >= 0;
      return triangles == 1;
    };
    for (std::size_t i = 0; i < tri_.size(); ++i)
      for (int k = 0; k < 3; ++k) {
        if (!on_boundary(corners_[i][std::size_t(k)], corners_[i][std::size_t((k + 1) % 3)])) continue;
        const Vec3 p0 = position(tri_[i][std::size_t(k)]), p1 = position(tri_[i][std::size_t((k + 1) % 3)]), p2 = position(tri_[i][std::size_t((k + 2) % 3)]);
        const Vec3 edge = sub(p1, p0), face_n = cross(edge, sub(p2, p0));
        Vec3 n = cross(edge, face_n);
        const double len = std::sqrt(dot(n, n)), elen2 = dot(edge, edge);
        if (len <= 0) continue;
        n = {n[0] / len, n[1] / len, n[2] / len};
        const double w = 10 * elen2;
        quadric_[surface(tri_[i][std::size_t(k)])].add_plane(n, -dot(n, p0), w);
        quadric_[surface(tri_[i][std::size_t((k + 1) % 3)])].add_plane(n, -dot(n, p0), w);
      }
  }

  // Slabs of equal vertex counts across the longest side of the bounding box, and their borders: the
  // corners of every triangle whose corners lie in more than one slab. A mesh too small to be worth
  // sharing out is one slab, without a border.
  void cut_into_slabs() {
    constexpr std::size_t kSlabs = 8, kLeastVerticesPerSlab = 12288;
    const std::size_t nv = alive_.size();
    slab_.assign(nv, 0);
    slab_border_.assign(nv, 0);
    slab_count_ = static_cast<std::uint8_t>(std::clamp<std::size_t>(nv / kLeastVerticesPerSlab, 1, kSlabs));
    if (slab_count_ == 1) return;
    std::array<float, 3> lo{}, hi{};
    for (std::size_t d = 0; d < 3; ++d) lo[d] = hi[d] = positions_[d];
    for (std::size_t i = 0; i < nv; ++i)
      for (std::size_t d = 0; d < 3; ++d) lo[d] = std::min(lo[d], positions_[3 * i + d]), hi[d] = std::max(hi[d], positions_[3 * i + d]);
    std::size_t axis = 0;
    for (std::size_t d = 1; d < 3; ++d)
      if (hi[d] - lo[d] > hi[axis] - lo[axis]) axis = d;
    std::vector<float> along(nv), cuts;
    for (std::size_t i = 0; i < nv; ++i) along[i] = positions_[3 * i + axis];
    auto from = along.begin();
    for (std::size_t k = 1; k < slab_count_; ++k) {
      const auto cut = along.begin() + std::ptrdiff_t(k * nv / slab_count_);
      std::nth_element(from, cut, along.end());
      cuts.push_back(*cut);
      from = cut;
    }
    for (std::size_t i = 0; i < nv; ++i)
      slab_[i] = static_cast<std::uint8_t>(std::upper_bound(cuts.begin(), cuts.end(), positions_[3 * i + axis]) - cuts.begin());
    for (const auto& c : corners_)
      if (slab_[c[0]] != slab_[c[1]] || slab_[c[0]] != slab_[c[2]])
        for (std::uint32_t a : c) slab_border_[a] = 1;
  }

  // Incident lists hold live triangles only: collapse() takes dead ones out.
  const std::vector<std::uint32_t>& live_incident(std::uint32_t v) const { return incident_[v]; }

  void unlink(std::uint32_t sv, std::uint32_t t) {
    auto& list = incident_[sv];
    const auto it = std::find(list.begin(), list.end(), t);
    if (it != list.end()) {
      *it = list.back();
      list.pop_back();
    }
  }

  int corner_of(std::uint32_t t, std::uint32_t sv) const {
    for (int k = 0; k < 3; ++k)
      if (corners_[t][std::size_t(k)] == sv) return k;
    return -1;
  }

  // The distinct one-ring of v (a handful of vertices: a linear scan beats sorting).
  void neighbours(std::uint32_t v, const std::vector<std::uint32_t>& tris, std::vector<std::uint32_t>& out) const {
    out.clear();
    for (std::uint32_t t : tris)
      for (std::uint32_t w : corners_[t])
        if (w != v && std::find(out.begin(), out.end(), w) == out.end()) out.push_back(w);
  }

  // The cheapest valid removal of v, checking candidates in order of cost and stopping at the first
  // valid one; candidates dearer than `bound` are not checked at all (their cost is only a lower bound
  // for later passes, kept until v's neighbourhood changes).
  void evaluate(std::uint32_t v, double bound, Worker& w) {
    Candidate& best = w.best;
    best.cost = kInfinity;
    best.target = kNone;
    const auto& tv = live_incident(v);
    const double cheapest = cheapest_removal(v, w);
    if (tv.empty()) return;
    // Most looks find nothing under the bound: the cheapest cost is all they need to keep.
    if (cheapest > bound) {
      best.cost = cheapest;
      return;
    }
    // Equal costs in the surface's order, as before the renumbering.
    std::sort(w.by_cost.begin(), w.by_cost.end(), [&](const auto& a, const auto& b) {
      return a.first != b.first ? a.first < b.first : outer_[a.second] < outer_[b.second];
    });
    for (const auto& [cost, u] : w.by_cost) {
      if (cost > bound) {
        best.cost = cost;  // a lower bound: nothing cheaper is valid
        return;
      }
      if (check(v, u, tv, w)) {
        best.cost = cost;
        best.target = u;
        return;
      }
    }
    // nothing valid at all: best stays infinite
  }

  // The cost of removing v into each live neighbour (into w.by_cost, the one-ring into w.nv), and the
  // cheapest, kept as v's cheapest_ and cheapest_to_ and returned; infinite for a vertex with no triangle.
  double cheapest_removal(std::uint32_t v, Worker& w) {
    cheapest_[v] = kInfinity;
    cheapest_to_[v] = kNone;
    w.by_cost.clear();
    const auto& tv = live_incident(v);
    if (tv.empty()) return kInfinity;
    neighbours(v, tv, w.nv);
    double cheapest = kInfinity;
    for (std::uint32_t u : w.nv)
      if (alive_[u]) {
        w.by_cost.push_back({std::sqrt(quadric_[v].mean_error(surface_position(u))), u});
        if (w.by_cost.back().first < cheapest) cheapest = w.by_cost.back().first, cheapest_to_[v] = u;
      }
    cheapest_[v] = cheapest;
    return cheapest;
  }

  // Before the first pass: every vertex's cheapest removal, which is what that pass's look at a vertex
  // finds before its bound stops it (the bound is tiny: the pass removes almost nothing, and its looks
  // were a tenth of decimation). Made here in the decimator's numbering, where a one-ring's data share
  // cache lines, instead of in rank order, where every look waited on memory. Each vertex is then
  // "looked at": only one whose cheapest fits the bound gets a full look, and collapses keep the cheapest
  // of a vertex whose ring changes up to date as they do for any vertex looked at. The same removals in
  // the same order as looking at each in the first pass.
  void look_at_every_vertex() {
    Worker w;
    for (std::uint32_t v = 0; v < alive_.size(); ++v) {
      if (!removable(v)) continue;  // never looked at
      cost_[v] = cheapest_removal(v, w);
      dirty_[v] = 0;
    }
  }

  // Whether removing v into u passes every check; fills `c.remap` when it does.
  bool check(std::uint32_t v, std::uint32_t u, const std::vector<std::uint32_t>& tv, Worker& w) {
    Candidate& c = w.best;
    auto& shared = w.shared;    // the triangles on edge (v, u)
    auto& u_faces = w.u_faces;  // u's triangles' corners, each sorted: made at the first face that moves
    const Vec3 pu = surface_position(u);
    const bool uv = !mesh_.texcoords.empty();
    shared.clear();
    for (std::uint32_t t : tv)
      if (corner_of(t, u) >= 0) shared.push_back(t);
    // A boundary vertex may only slide along its boundary edge; an interior one may go anywhere.
    if (boundary_[v] ? shared.size() != 1 : shared.size() != 2) return false;
    const auto& tu = live_incident(u);
    // Each of v's copies must map onto the copy of u that shares its chart (its UV and normal): the
    // copies meet on the collapsing edge's triangles. A copy that does not reach the edge would tear its chart.
    c.remap.clear();
    u_faces.clear();
    for (std::uint32_t t : shared) {
      const std::uint32_t av = tri_[t][std::size_t(corner_of(t, v))], au = tri_[t][std::size_t(corner_of(t, u))];
      const auto m = std::find_if(c.remap.begin(), c.remap.end(), [&](const auto& r) { return r.first == av; });
      if (m == c.remap.end()) c.remap.push_back({av, au});
      else if (m->second != au) return false;
    }
    for (std::uint32_t t : tv) {
      if (corner_of(t, u) >= 0) continue;
      const int k = corner_of(t, v);
      const std::uint32_t av = tri_[t][std::size_t(k)];
      const auto m = std::find_if(c.remap.begin(), c.remap.end(), [&](const auto& r) { return r.first == av; });
      if (m == c.remap.end()) return false;
      std::array<std::uint32_t, 3> moved = tri_[t], moved_corners = corners_[t];
      moved[std::size_t(k)] = m->second;
      moved_corners[std::size_t(k)] = u;
      // The face must not flip or fold over, nor collapse to nothing.
      // Corners from the decimator's copy of the positions (a seam's copies share theirs), which is near
      // the ring's other data: the mesh's array is in the file's order.
      const Vec3 p0 = surface_position(corners_[t][0]), p1 = surface_position(corners_[t][1]), p2 = surface_position(corners_[t][2]);
      const Vec3 n_old = cross(sub(p1, p0), sub(p2, p0));
      Vec3 q[3] = {p0, p1, p2};
      q[k] = pu;
      const Vec3 n_new = cross(sub(q[1], q[0]), sub(q[2], q[0]));
      const double lo = std::sqrt(dot(n_old, n_old)), ln = std::sqrt(dot(n_new, n_new));
      if (ln <= 1e-12 * lo || dot(n_old, n_new) < o_.minFaceCosine * lo * ln) return false;
      // ...nor face away from the original surface at any of its corners (so turns cannot add up).
      for (std::uint32_t a : moved_corners) {
        const float* sn = &normals_[3 * std::size_t(a)];
        if (n_new[0] * sn[0] + n_new[1] * sn[1] + n_new[2] * sn[2] <= 0) return false;
      }
      // The same in the texture: the UV triangle keeps its orientation and some area (a triangle the
      // input left without UV area has no orientation to keep, so it is not changed at all).
      if (uv) {
        const double before = uv_area(tri_[t][0], tri_[t][1], tri_[t][2]), after = uv_area(moved[0], moved[1], moved[2]);
        if (before == 0 || after == 0 || (before > 0) != (after > 0)) return false;
        // Where the input's layout folds (triangles of both orientations meet), a triangle must not carry
        // its orientation to a corner whose input triangles all had the other one: it would overlap them.
        const std::uint8_t side = after > 0 ? 1 : 2;
        for (std::uint32_t a : moved)
          if (!(uv_orientations_[a] & side)) return false;
      }
      // No triangle may end up twice (a tetrahedron folding onto itself).
      std::array<std::uint32_t, 3> y = moved_corners;
      std::sort(y.begin(), y.end());
      if (u_faces.empty())
        for (std::uint32_t other : tu) {
          u_faces.push_back(corners_[other]);
          std::sort(u_faces.back().begin(), u_faces.back().end());
        }
      if (std::find(u_faces.begin(), u_faces.end(), y) != u_faces.end()) return false;
    }
    // Link condition (last: it is the dearest check): v and u may share no neighbour but the apexes of
    // the triangles on edge (v, u), or the collapse would pinch the surface into a non-manifold edge.
    w.opposite.clear();
    for (std::uint32_t t : shared)
      for (std::uint32_t a : corners_[t])
        if (a != v && a != u) w.opposite.push_back(a);
    neighbours(u, tu, w.nu);
    for (std::uint32_t x : w.nv)
      if (x != u && std::find(w.nu.begin(), w.nu.end(), x) != w.nu.end() && std::find(w.opposite.begin(), w.opposite.end(), x) == w.opposite.end())
        return false;
    return true;
  }

  void collapse(std::uint32_t v, const Candidate& c, std::uint64_t when, Worker& worker) {
    const std::uint32_t u = c.target;
    // The vertices whose ring changes, each with whether a triangle that stays has it beside u.
    std::vector<std::uint64_t>& touched = worker.touched;
    touched.clear();
    for (std::uint32_t t : incident_[v]) {
      const bool stays = corner_of(t, u) < 0;
      for (std::uint32_t sv : corners_[t]) touched.push_back(std::uint64_t(sv) << 1 | std::uint64_t(stays));
      if (!stays) {
        tri_alive_[t] = 0;
        ++worker.removed;
        for (std::size_t j = 0; j < 3; ++j) {
          release(tri_[t][j], when);
          if (corners_[t][j] != v) unlink(corners_[t][j], t);
        }
        continue;
      }
      const int k = corner_of(t, v);
      const std::uint32_t from = tri_[t][std::size_t(k)];
      const auto m = std::find_if(c.remap.begin(), c.remap.end(), [&](const auto& r) { return r.first == from; });
      tri_[t][std::size_t(k)] = m->second;
      corners_[t][std::size_t(k)] = u;
      ++refcount_[m->second];
      release(from, when);
      incident_[u].push_back(t);
    }
    incident_[v].clear();
    incident_[v].shrink_to_fit();
    quadric_[u] += quadric_[v];
    alive_[v] = 0;
    dirty_[u] = 1;  // its quadric changed: every cost it has is new
    // Only the vertices whose one-ring changed need a new look; elsewhere a cached cost is still a lower bound.
    std::sort(touched.begin(), touched.end());
    for (std::size_t j = 0; j < touched.size(); ++j) {
      const auto w = std::uint32_t(touched[j] >> 1);
      if (j + 1 < touched.size() && std::uint32_t(touched[j + 1] >> 1) == w) continue;  // its last entry has the flag if any does
      if (w == v || w == u) continue;
      ring_changed(w, u, v, touched[j] & 1);
      // u is now beside each of v's neighbours: where those lie in another slab, both are on its border.
      // (Never so for a removal off the border, the only ones made beside other slabs' removals.)
      if (slab_[w] != slab_[u]) slab_border_[w] = slab_border_[u] = 1;
    }
  }

  // w's one-ring lost v and may have gained u (or, at a boundary, lost u too); nothing else about w
  // changed. Its cheapest cost over every neighbour, valid or not, is what a new look would find before
  // the bound stops it, so it is worked out here from the cheapest before, and w needs a full look only
  // when its cheapest neighbour is gone. (The same figure, to the bit, as looking again: most looks at a
  // vertex whose ring changed found nothing under the bound.)
  void ring_changed(std::uint32_t w, std::uint32_t u, std::uint32_t v, bool beside_u) {
    if (dirty_[w]) return;  // already waiting for a full look
    bool has_u = beside_u;
    for (std::size_t j = 0; !has_u && j < incident_[w].size(); ++j) has_u = corner_of(incident_[w][j], u) >= 0;
    if (cheapest_to_[w] == v || (cheapest_to_[w] == u && !has_u)) {
      dirty_[w] = 1;
      return;
    }
    if (has_u) {
      const double c = std::sqrt(quadric_[w].mean_error(surface_position(u)));
      if (c < cheapest_[w]) cheapest_[w] = c, cheapest_to_[w] = u;
    }
    cost_[w] = cheapest_[w];
  }

  void release(std::uint32_t a, std::uint64_t when) {
    if (--refcount_[a] == 0) last_use_[a] = when;
  }

  const TriangleMesh& mesh_;
  const SurfaceTopology& s_;
  const DecimationOptions& o_;
  std::vector<std::uint32_t> inner_, outer_;  // surface vertex -> the decimator's number, and back
  std::vector<std::uint32_t> surface_of_;      // mesh vertex -> the decimator's number
  std::vector<float> positions_, normals_;     // per vertex in the decimator's numbering, as the surface's
  std::vector<std::uint8_t> boundary_, non_manifold_;
  std::vector<std::array<std::uint32_t, 3>> tri_;
  std::vector<std::array<std::uint32_t, 3>> corners_;  // tri_ as surface vertices: the one-ring walks read these, not surfaceOf
  std::vector<std::uint32_t> prim_;
  std::vector<std::uint8_t> tri_alive_;
  std::size_t alive_tris_ = 0;
  std::vector<std::vector<std::uint32_t>> incident_;
  std::vector<std::uint8_t> alive_, dirty_;
  std::vector<double> cost_;
  std::vector<double> cheapest_;            // per vertex: the least cost over its whole one-ring, valid or not
  std::vector<std::uint32_t> cheapest_to_;  // the neighbour it is to
  std::vector<Quadric> quadric_;
  std::vector<std::uint32_t> refcount_;
  std::vector<std::uint64_t> last_use_;
  std::vector<std::uint8_t> uv_orientations_;  // per mesh vertex: bit 0 a positive, bit 1 a negative UV triangle in the input
  std::vector<std::uint8_t> slab_, slab_border_;  // per vertex (see decimate())
  std::uint8_t slab_count_ = 1;
};

// The slabs' workers: threads beside the caller's that take slabs of whatever sweep is running, until
// the decimation ends (or throws: they are joined either way). A helper joins a sweep only with a spare
// turn of `cores` (when given): work that shares those cores never waits for it.
class SlabCrew {
 public:
  SlabCrew(int helpers, WorkerLimit* cores) : cores_(cores) {
    for (int i = 0; i < helpers; ++i)
      threads_.emplace_back([this] {
        while (crew_.wait_for_loop(std::chrono::milliseconds(100))) {
          // A spare turn can wait a whole level's measurement; decimation's end does not wait for it.
          const WorkerTurn turn(cores_, Turn::Spare, [this] { return ending_.load(); });
          if (!turn.held()) return;
          crew_.help(std::chrono::milliseconds(0));
        }
      });
  }
  ~SlabCrew() {
    ending_ = true;
    if (cores_) cores_->wake();
    crew_.close();
    for (auto& t : threads_) t.join();
  }
  SlabCrew(const SlabCrew&) = delete;
  SlabCrew& operator=(const SlabCrew&) = delete;

  // fn(slab) for every slab, on this thread and the helpers; rethrows the first slab's exception.
  template <typename Fn>
  void for_each_slab(std::size_t slabs, Fn&& fn) {
    std::vector<std::exception_ptr> failed(slabs);
    crew_.run(slabs, 1, [&](std::size_t b, std::size_t e) {
      for (std::size_t k = b; k < e; ++k) try {
          fn(k);
        } catch (...) {
          failed[k] = std::current_exception();
        }
    });
    for (const auto& f : failed)
      if (f) std::rethrow_exception(f);
  }

 private:
  WorkerLimit* cores_;
  std::atomic<bool> ending_{false};
  WorkCrew crew_;
  std::vector<std::thread> threads_;
};

struct Visit {
  std::uint32_t position;  // in the pass's order
  std::uint32_t vertex;
};

}  // namespace

// Each pass visits the vertices in rank order. Slabs of the surface go to the cores: a removal of a
// vertex off its slab's border reads and writes only its own slab's vertices and triangles (its ring
// lies in its slab, and so does every triangle it changes), so such removals in different slabs can
// run at once and the result is what visiting them one after another in rank order gives. The border's
// vertices are visited after the pass's others, in rank order, one at a time (a removal there can join
// two slabs: both ends of every edge it makes between slabs join the border). The cut into slabs does
// not depend on the number of threads, so neither does the result. A level is taken after the removal
// that reaches its target, as on one core: slabs share out only stretches of the pass too short to
// remove the triangles left to the target (a removal takes at most 2), and the last ones before it are
// visited one at a time.
Decimation decimate(const TriangleMesh& mesh, const SurfaceTopology& surface, const std::vector<std::uint32_t>& priority,
                    const DecimationOptions& options, Progress& progress, const std::function<void(std::size_t, DecimatedLevel&)>& level_saved,
                    WorkerLimit* shared_cores) {
  Decimation out;
  DecimatedLevel finest;
  finest.target = 1;
  for (const Primitive& p : mesh.primitives) {
    finest.indices.push_back(p.indices);
    finest.triangles += static_cast<std::uint32_t>(p.indices.size() / 3);
  }
  out.levels.push_back(std::move(finest));
  out.levelsUsed.assign(mesh.vertexCount(), 1);

  progress.begin("levels of detail", surface.meshTriangle.size());  // one surface triangle each, as d holds them
  Decimator d(mesh, surface, options);
  const double initial = double(d.initial_triangles());
  std::vector<double> targets = options.targets;
  std::sort(targets.rbegin(), targets.rend());
  const double diag = surface.diagonal > 0 ? surface.diagonal : 1;
  const double max_bound = options.maxError * diag;
  double bound = 1e-5 * diag;
  std::size_t next = 0;
  std::vector<std::uint32_t> order(priority.size());
  for (std::size_t i = 0; i < priority.size(); ++i) order[i] = d.inner(priority[i]);

  const std::size_t slabs = d.slab_count();
  std::vector<Worker> workers(slabs);
  SlabCrew crew(std::min(hardware_threads(options.threads), int(slabs)) - 1, shared_cores);
  std::vector<std::vector<Visit>> slab_visits(slabs);
  std::vector<std::size_t> cursor(slabs);
  std::vector<Visit> border_visits;
  // A removal's time: positions of the passes one after another, the border's after its pass's others.
  std::uint64_t pass_start = 1;

  // After a removal: takes the level whose target it reached; true once every target is.
  auto removed = [&](Worker& w) {
    d.settle(w);
    if (double(d.alive_triangles()) <= targets[next] * initial) {
      DecimatedLevel level = d.snapshot(targets[next], bound);
      if (level.triangles < out.levels.back().triangles) {
        d.mark_used(out.levelsUsed, static_cast<std::uint32_t>(out.levels.size() + 1));
        out.levels.push_back(std::move(level));
        if (level_saved) level_saved(out.levels.size() - 1, out.levels.back());
      }
      ++next;
    }
    return next == targets.size();
  };
  constexpr std::size_t kPrefetchAhead = 16, kLongestStretch = 1 << 16, kShortestStretch = 1 << 8;
  while (next < targets.size()) {
    for (auto& v : slab_visits) v.clear();
    border_visits.clear();
    for (std::size_t i = 0; i < order.size(); ++i) {
      const std::uint32_t v = order[i];
      (d.on_slab_border(v) ? border_visits : slab_visits[d.slab(v)]).push_back({std::uint32_t(i), v});
    }
    std::fill(cursor.begin(), cursor.end(), 0);
    bool done = false;
    for (std::size_t i = 0; i < order.size() && !done;) {
      // Removals that cannot reach the next target: the triangles it leaves to lose, over the most a
      // removal takes. (None when a removal reached two targets at once: the next one takes the second.)
      const auto target_count = static_cast<std::size_t>(std::floor(targets[next] * initial));
      const std::size_t alive = d.alive_triangles();
      const std::size_t room = alive > target_count ? (alive - target_count - 1) / 2 : 0;
      const std::size_t stretch = std::min({order.size() - i, room, kLongestStretch});
      if (stretch < kShortestStretch) {
        const std::uint32_t v = order[i];
        if (!d.on_slab_border(v)) {
          Worker& w = workers[d.slab(v)];
          if (d.try_remove(v, bound, pass_start + i, w)) done = removed(w);
        }
        ++i;
        continue;
      }
      const std::size_t end = i + stretch;
      crew.for_each_slab(slabs, [&](std::size_t k) {
        const std::vector<Visit>& visits = slab_visits[k];
        std::size_t j = cursor[k];
        while (j < visits.size() && visits[j].position < i) ++j;  // visited one at a time
        for (; j < visits.size() && visits[j].position < end; ++j) {
          if (j + 2 * kPrefetchAhead < visits.size()) d.prefetch_far(visits[j + 2 * kPrefetchAhead].vertex);
          if (j + kPrefetchAhead < visits.size()) d.prefetch_ring(visits[j + kPrefetchAhead].vertex, bound);
          d.try_remove(visits[j].vertex, bound, pass_start + visits[j].position, workers[k]);
        }
        cursor[k] = j;
      });
      for (Worker& w : workers) d.settle(w);
      i = end;
      progress.advance(d.initial_triangles() - d.alive_triangles());
    }
    for (std::size_t j = 0; j < border_visits.size() && !done; ++j) {
      Worker& w = workers[0];
      if (d.try_remove(border_visits[j].vertex, bound, pass_start + order.size() + border_visits[j].position, w)) done = removed(w);
    }
    if (done) break;
    pass_start += 2 * order.size();
    // A pass skips dead vertices without a side effect: the next one need not visit them.
    std::erase_if(order, [&](std::uint32_t v) { return !d.removable(v); });
    // The next pass runs at a larger bound, but never at one where nothing deferred would fit.
    double cheapest = kInfinity;
    for (Worker& w : workers) cheapest = std::min(cheapest, std::exchange(w.cheapest_deferred, kInfinity));
    if (bound >= max_bound || cheapest > max_bound) break;
    bound = std::min(std::max(bound * 1.5, cheapest), max_bound);
  }
  // A target the error bound (or the seams) keeps out of reach still gets a level: the closest count
  // reached, when it is clearly coarser than the last level saved (a near copy of it would cost a client
  // an index buffer for nothing). The caller tells the user it fell short.
  if (next < targets.size() && double(d.alive_triangles()) <= 0.8 * double(out.levels.back().triangles)) {
    d.mark_used(out.levelsUsed, static_cast<std::uint32_t>(out.levels.size() + 1));
    out.levels.push_back(d.snapshot(targets[next], bound));
    if (level_saved) level_saved(out.levels.size() - 1, out.levels.back());
  }
  progress.end();
  out.lastUse = d.last_use();
  return out;
}

}  // namespace texmesh
