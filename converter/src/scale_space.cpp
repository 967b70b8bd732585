#include "scale_space.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <exception>
#include <limits>

#include "instruction_sets.h"
#include "parallel.h"
#include "radix_sort.h"
#include "scale_space_1d.h"

namespace texmesh {
namespace {

// Feature points of one scale: vertices with a sign change of the response along an incident edge.
// Each vertex's marks are its own, so the vertices are split between threads.
void mark_zero_crossings(const SurfaceTopology& s, const std::vector<double>& response, int scale, ScaleSpace& out, int threads) {
  double peak = 0;
  for (double r : response) peak = std::max(peak, std::fabs(r));
  const double tolerance = peak * 1e-9;  // numerical noise around zero is not a crossing
  std::atomic<std::uint32_t> count{0};
  parallel_for(s.vertexCount(), threads, [&](std::size_t b, std::size_t e) {
    std::uint32_t here = 0;
    for (std::size_t v = b; v < e; ++v) {
      const double rv = response[v];
      if (std::fabs(rv) <= tolerance) continue;
      bool crossing = false;
      for (std::uint32_t k = s.offsets[v]; k < s.offsets[v + 1] && !crossing; ++k) {
        const double rw = response[s.neighbors[k]];
        crossing = std::fabs(rw) > tolerance && (rv > 0) != (rw > 0);
      }
      if (!crossing) continue;
      ++here;
      out.rank[v] = static_cast<std::int16_t>(scale);
      ++out.persistence[v];
      out.featureMask[v] |= std::uint64_t(1) << scale;
    }
    count += here;
  });
  out.featureCounts.push_back(count.load());
}

// Normal component of (mean of neighbours - x) at every vertex: the umbrella Laplacian, scale 0.
std::vector<double> umbrella_response(const SurfaceTopology& s) {
  std::vector<double> r(s.vertexCount(), 0.0);
  for (std::size_t v = 0; v < s.vertexCount(); ++v) {
    const std::uint32_t b = s.offsets[v], e = s.offsets[v + 1];
    if (b == e) continue;
    double m[3] = {0, 0, 0};
    for (std::uint32_t i = b; i < e; ++i)
      for (int d = 0; d < 3; ++d) m[d] += s.positions[3 * std::size_t(s.neighbors[i]) + std::size_t(d)];
    for (int d = 0; d < 3; ++d) r[v] += (m[d] / (e - b) - s.positions[3 * v + std::size_t(d)]) * s.normals[3 * v + std::size_t(d)];
  }
  return r;
}

// (W x)_v, the mean of v's neighbours in x (an isolated vertex keeps its place), each coordinate handed
// to emit(i, mean) for its index i in x, for the vertices [b, e).
template <typename Emit>
void neighbour_mean(const SurfaceTopology& s, const float* x, std::size_t b, std::size_t e, Emit&& emit) {
  for (std::size_t v = b; v < e; ++v) {
    const std::uint32_t nb = s.offsets[v], ne = s.offsets[v + 1];
    if (nb == ne) {
      for (std::size_t d = 0; d < 3; ++d) emit(3 * v + d, x[3 * v + d]);
      continue;
    }
    float m[3] = {0, 0, 0};
    for (std::uint32_t k = nb; k < ne; ++k)
      for (int d = 0; d < 3; ++d) m[d] += x[3 * std::size_t(s.neighbors[k]) + std::size_t(d)];
    const float inv = 1.0f / float(ne - nb);
    for (std::size_t d = 0; d < 3; ++d) emit(3 * v + d, m[d] * inv);
  }
}

// out[v] += c * x[v] for v in [b, e), eight lanes at a time: the same sums as the plain loop, which
// GCC's -O2 leaves scalar (its cheapest vectorisation refuses a loop with a remainder).
TEXMESH_FOR_EACH_X86_LEVEL void add_scaled(float* out, const float* x, float c, std::size_t b, std::size_t e) {
  using Lanes = float __attribute__((vector_size(32)));
  const Lanes scale = {c, c, c, c, c, c, c, c};
  std::size_t v = b;
  for (; v + 8 <= e; v += 8) {
    Lanes o, a;
    std::memcpy(&o, out + v, sizeof o);
    std::memcpy(&a, x + v, sizeof a);
    o += scale * a;
    std::memcpy(out + v, &o, sizeof o);
  }
  for (; v < e; ++v) out[v] += c * x[v];
}

}  // namespace

// Every scale's smoothing at once. Smoothing to scale i is heat diffusion for time tau_i with the
// random-walk Laplacian L = I - W, exp(-tau L) x, as a Chebyshev expansion on L's spectrum [0, 2]:
// exp(-tau (1 + y)) = sum_k c_k T_k(y) with c_0 = T(0; tau), c_k = 2 (-1)^k T(k; tau), T the discrete
// Gaussian kernel (modified Bessel functions); about 4 sqrt(tau) terms where explicit steps would need
// 2 tau products with W. The terms T_k(Y) x (Y = L - I = -W) are the same for every tau, only their
// coefficients differ, so one recurrence, as long as the largest scale needs, serves all scales: each
// term's component along the normal goes into each scale that still needs it (the response of scale i
// at v is (exp(-tau_i L) x - x)_v . n_v, so that component is all it needs). Each thread keeps its share
// of the vertices through every term, the threads meeting between terms (a term reads the neighbours'
// previous one); the calling thread reports the terms to `progress` and, if it says stop, every thread
// leaves at the next meeting.
std::vector<std::vector<float>> smoothed_along_normals(const SurfaceTopology& s, const std::vector<double>& taus, int threads, Progress& progress) {
  const std::size_t nv = s.vertexCount(), scales = taus.size();
  std::vector<int> terms(scales);
  std::vector<std::vector<float>> coefficient(scales);  // coefficient[i][k]: c_k for tau_i
  int most = 0;
  for (std::size_t i = 0; i < scales; ++i) {
    terms[i] = static_cast<int>(std::ceil(4 * std::sqrt(taus[i]))) + 10;
    const std::vector<double> kernel = gaussian_kernel(std::sqrt(taus[i]), terms[i]);
    for (int k = 0; k <= terms[i]; ++k)
      coefficient[i].push_back(float((k == 0 ? 1.0 : 2.0 * (k % 2 ? -1.0 : 1.0)) * kernel[std::size_t(terms[i] + k)]));
    most = std::max(most, terms[i]);
  }
  std::vector<std::vector<float>> sum(scales, std::vector<float>(nv));  // sum[i][v]: (sum_k c_k T_k x)_v . n_v
  std::vector<float> first(s.positions), second(3 * nv);
  const float* normal = s.normals.data();
  auto along_normal = [normal](const float* x, std::size_t v) { return x[3 * v] * normal[3 * v] + x[3 * v + 1] * normal[3 * v + 1] + x[3 * v + 2] * normal[3 * v + 2]; };
  // Adds term k, whose entries for the range are in t, to every scale that needs it. Its component along
  // the normal is taken once (in `component`, indexed like the vertices), so that each scale's sum is
  // a contiguous multiply-add in vector lanes.
  std::vector<float> component(nv);
  auto add_term = [&](int k, const float* t, std::size_t b, std::size_t e) {
    float* along = component.data();
    for (std::size_t v = b; v < e; ++v) along[v] = along_normal(t, v);
    for (std::size_t i = 0; i < scales; ++i) {
      if (terms[i] < k) continue;
      const float c = coefficient[i][std::size_t(k)];
      float* out = sum[i].data();
      add_scaled(out, along, c, b, e);
    }
  };
  progress.begin("scale space", std::uint64_t(most));
  // A stop reported after term k takes effect at the meeting before term k + 1: a thread reading the flag
  // after the meeting of term k may or may not see it yet, so what it reads must not matter there.
  std::atomic<int> stop_before{std::numeric_limits<int>::max()};
  std::exception_ptr stopped;
  parallel_passes(nv, threads, [&](std::size_t b, std::size_t e, auto&& sync) {
    float *previous = first.data(), *current = second.data();
    const bool reports = b == 0;  // the calling thread's share (parallel_passes runs the first range there)
    auto report = [&](int k) {
      if (!reports) return;
      try {
        progress.advance(std::uint64_t(k));
      } catch (...) {
        stopped = std::current_exception();
        stop_before = k + 1;
      }
    };
    add_term(0, previous, b, e);
    neighbour_mean(s, previous, b, e, [&](std::size_t i, float mean) { current[i] = -mean; });  // T_1(Y) x
    add_term(1, current, b, e);
    report(1);
    for (int k = 2; k <= most; ++k) {
      sync();
      if (stop_before.load() <= k) return;
      // T_{k+1} = 2 Y T_k - T_{k-1}, written over T_{k-1} (each entry is read only by its own vertex).
      neighbour_mean(s, current, b, e, [&](std::size_t i, float mean) { previous[i] = -2.0f * mean - previous[i]; });
      add_term(k, previous, b, e);
      std::swap(previous, current);
      report(k);
    }
  });
  if (stopped) std::rethrow_exception(stopped);
  progress.end();
  return sum;
}

namespace {

// `umbrella`: the unsmoothed response (scale 0), umbrella_response(s).
void analyze_surface(const SurfaceTopology& s, const std::vector<double>& umbrella, const ScaleSpaceOptions& options, ScaleSpace& out,
                     Progress& progress) {
  const double h = s.meanEdgeLength > 0 ? s.meanEdgeLength : 1;
  const int threads = hardware_threads(options.threads);
  mark_zero_crossings(s, umbrella, 0, out, threads);
  // Diffusing for time tau spreads a point into a Gaussian of variance about tau h^2 / 2 on a mesh of
  // edge length h, so sigma_i needs tau_i = 2 sigma_i^2 / h^2.
  std::vector<double> taus;
  for (std::size_t i = 1; i < out.sigmas.size(); ++i) taus.push_back(2 * out.sigmas[i] * out.sigmas[i] / (h * h));
  const std::vector<std::vector<float>> smoothed = smoothed_along_normals(s, taus, threads, progress);
  std::vector<double> own(s.vertexCount()), response(s.vertexCount());
  for (std::size_t v = 0; v < own.size(); ++v)
    for (std::size_t d = 0; d < 3; ++d) own[v] += double(s.positions[3 * v + d]) * s.normals[3 * v + d];
  for (std::size_t i = 0; i < smoothed.size(); ++i) {
    for (std::size_t v = 0; v < own.size(); ++v) response[v] = double(smoothed[i][v]) - own[v];
    mark_zero_crossings(s, response, static_cast<int>(i + 1), out, threads);
  }
}

// --- cylindrical: R(alpha, y) on a grid ---

struct CylinderGrid {
  int na = 0, ny = 0;
  double y0 = 0, dy = 1, arc = 1;  // arc: model length of one alpha cell at the mean radius
  std::vector<double> r;           // na * ny, row-major in y
  std::vector<double> alpha, y;    // per vertex, in cell units
};

CylinderGrid resample_cylinder(const SurfaceTopology& s, int axis) {
  const std::size_t nv = s.vertexCount();
  const int a = axis, b = (axis + 1) % 3, c = (axis + 2) % 3;
  double cb = 0, cc = 0, ymin = INFINITY, ymax = -INFINITY;
  for (std::size_t v = 0; v < nv; ++v) {
    cb += s.positions[3 * v + std::size_t(b)];
    cc += s.positions[3 * v + std::size_t(c)];
    ymin = std::min<double>(ymin, s.positions[3 * v + std::size_t(a)]);
    ymax = std::max<double>(ymax, s.positions[3 * v + std::size_t(a)]);
  }
  cb /= double(nv);
  cc /= double(nv);
  std::vector<double> radius(nv), angle(nv);
  double mean_r = 0;
  for (std::size_t v = 0; v < nv; ++v) {
    const double db = s.positions[3 * v + std::size_t(b)] - cb, dc = s.positions[3 * v + std::size_t(c)] - cc;
    radius[v] = std::hypot(db, dc);
    angle[v] = std::atan2(dc, db) + M_PI;  // [0, 2 pi]
    mean_r += radius[v];
  }
  mean_r = std::max(mean_r / double(nv), 1e-12);
  const double height = std::max(ymax - ymin, 1e-12), circumference = 2 * M_PI * mean_r;
  const double ds = std::sqrt(circumference * height / double(std::max<std::size_t>(nv, 1)));
  CylinderGrid g;
  g.na = std::clamp(static_cast<int>(std::lround(circumference / ds)), 8, 4096);
  g.ny = std::clamp(static_cast<int>(std::lround(height / ds)), 2, 4096);
  g.arc = circumference / g.na;
  g.y0 = ymin;
  g.dy = height / g.ny;
  g.r.assign(std::size_t(g.na) * std::size_t(g.ny), 0.0);
  std::vector<int> hits(g.r.size(), 0);
  g.alpha.resize(nv);
  g.y.resize(nv);
  for (std::size_t v = 0; v < nv; ++v) {
    g.alpha[v] = angle[v] / (2 * M_PI) * g.na - 0.5;
    g.y[v] = (s.positions[3 * v + std::size_t(a)] - ymin) / g.dy - 0.5;
    const int ia = ((static_cast<int>(std::lround(g.alpha[v])) % g.na) + g.na) % g.na;
    const int iy = std::clamp(static_cast<int>(std::lround(g.y[v])), 0, g.ny - 1);
    g.r[std::size_t(iy) * std::size_t(g.na) + std::size_t(ia)] += radius[v];
    ++hits[std::size_t(iy) * std::size_t(g.na) + std::size_t(ia)];
  }
  for (std::size_t i = 0; i < g.r.size(); ++i)
    if (hits[i]) g.r[i] /= hits[i];
  // Cells no vertex fell in take the mean of filled neighbours, growing inwards from filled ones.
  for (int pass = 0; pass < 256; ++pass) {
    bool empty_left = false;
    std::vector<int> new_hits = hits;
    for (int y = 0; y < g.ny; ++y)
      for (int x = 0; x < g.na; ++x) {
        const std::size_t i = std::size_t(y) * std::size_t(g.na) + std::size_t(x);
        if (hits[i]) continue;
        double sum = 0;
        int n = 0;
        const int nx[4] = {(x + 1) % g.na, (x + g.na - 1) % g.na, x, x};
        const int nyy[4] = {y, y, y + 1, y - 1};
        for (int k = 0; k < 4; ++k) {
          if (nyy[k] < 0 || nyy[k] >= g.ny) continue;
          const std::size_t j = std::size_t(nyy[k]) * std::size_t(g.na) + std::size_t(nx[k]);
          if (hits[j]) sum += g.r[j], ++n;
        }
        if (n) g.r[i] = sum / n, new_hits[i] = 1;
        else empty_left = true;
      }
    hits.swap(new_hits);
    if (!empty_left) break;
  }
  for (std::size_t i = 0; i < g.r.size(); ++i)
    if (!hits[i]) g.r[i] = mean_r;
  return g;
}

// Convolves every row (along alpha, wrapped) or every column (along y, mirrored) of the grid.
std::vector<double> filter_grid(const CylinderGrid& g, const std::vector<double>& in, const std::vector<double>& kernel, bool along_alpha) {
  std::vector<double> out(in.size());
  if (along_alpha) {
    for (int y = 0; y < g.ny; ++y) {
      std::vector<double> row(in.begin() + std::ptrdiff_t(y) * g.na, in.begin() + std::ptrdiff_t(y + 1) * g.na);
      const auto f = convolve(row, kernel, Ends::Wrap);
      std::copy(f.begin(), f.end(), out.begin() + std::ptrdiff_t(y) * g.na);
    }
  } else {
    std::vector<double> col(std::size_t(g.ny));
    for (int x = 0; x < g.na; ++x) {
      for (int y = 0; y < g.ny; ++y) col[std::size_t(y)] = in[std::size_t(y) * std::size_t(g.na) + std::size_t(x)];
      const auto f = convolve(col, kernel, Ends::Mirror);
      for (int y = 0; y < g.ny; ++y) out[std::size_t(y) * std::size_t(g.na) + std::size_t(x)] = f[std::size_t(y)];
    }
  }
  return out;
}

double sample_grid(const CylinderGrid& g, const std::vector<double>& grid, double a, double y) {
  y = std::clamp(y, 0.0, double(g.ny - 1));
  const int y0 = std::min(static_cast<int>(std::floor(y)), g.ny - 1), y1 = std::min(y0 + 1, g.ny - 1);
  const double fy = y - y0, fa = a - std::floor(a);
  const int a0 = ((static_cast<int>(std::floor(a)) % g.na) + g.na) % g.na, a1 = (a0 + 1) % g.na;
  auto at = [&](int yy, int aa) { return grid[std::size_t(yy) * std::size_t(g.na) + std::size_t(aa)]; };
  return (1 - fy) * ((1 - fa) * at(y0, a0) + fa * at(y0, a1)) + fy * ((1 - fa) * at(y1, a0) + fa * at(y1, a1));
}

void analyze_cylindrical(const SurfaceTopology& s, const ScaleSpaceOptions& options, ScaleSpace& out, Progress& progress) {
  const CylinderGrid g = resample_cylinder(s, options.axis);
  const int threads = hardware_threads(options.threads);
  progress.begin("scale space (cylindrical)", out.sigmas.size());
  std::vector<double> response(s.vertexCount());
  for (std::size_t i = 0; i < out.sigmas.size(); ++i) {
    // phi and psi of eq. 1: sigma in each direction's own sample spacing, so the filter is isotropic in
    // model units although alpha cells and y cells differ in length.
    const double sa = out.sigmas[i] / g.arc, sy = out.sigmas[i] / g.dy;
    std::vector<double> ga{1.0}, gy{1.0}, la{1.0, -2.0, 1.0}, ly{1.0, -2.0, 1.0};  // scale 0: no smoothing
    if (i > 0) {
      const int ha = window_half_width(sa, options.windowSigmas), hy = window_half_width(sy, options.windowSigmas);
      ga = gaussian_kernel(sa, ha);
      gy = gaussian_kernel(sy, hy);
      la = log_kernel(sa, ha);
      ly = log_kernel(sy, hy);
    }
    // LoG = d2/dalpha2 (G_y * R) + d2/dy2 (G_alpha * R), each in model units (two separable passes each).
    const auto a_part = filter_grid(g, filter_grid(g, g.r, gy, false), la, true);
    const auto y_part = filter_grid(g, filter_grid(g, g.r, ga, true), ly, false);
    std::vector<double> log(g.r.size());
    for (std::size_t k = 0; k < log.size(); ++k) log[k] = a_part[k] / (g.arc * g.arc) + y_part[k] / (g.dy * g.dy);
    for (std::size_t v = 0; v < s.vertexCount(); ++v) response[v] = sample_grid(g, log, g.alpha[v], g.y[v]);
    mark_zero_crossings(s, response, static_cast<int>(i), out, threads);
    progress.advance(i + 1);
  }
  progress.end();
}

}  // namespace

std::vector<double> default_sigmas(double mean_edge, double diagonal, int scales) {
  std::vector<double> s{0.0};
  for (int i = 1; i < scales; ++i) {
    const double sigma = std::min(mean_edge * std::pow(2.0, (i - 1) / 2.0), diagonal / 4);
    if (sigma <= s.back()) break;
    s.push_back(sigma);
  }
  return s;
}

ScaleSpace analyze_scale_space(const SurfaceTopology& surface, const ScaleSpaceOptions& options, Progress& progress) {
  ScaleSpace out;
  const std::size_t nv = surface.vertexCount();
  out.sigmas = options.sigmas.empty() ? default_sigmas(surface.meanEdgeLength, surface.diagonal, options.scales) : options.sigmas;
  if (out.sigmas.empty() || out.sigmas.front() != 0) out.sigmas.insert(out.sigmas.begin(), 0.0);
  if (out.sigmas.size() > 63) out.sigmas.resize(63);  // feature masks are 64-bit
  out.rank.assign(nv, -1);
  out.persistence.assign(nv, 0);
  out.featureMask.assign(nv, 0);
  out.strength.resize(nv);
  const std::vector<double> r0 = umbrella_response(surface);
  for (std::size_t v = 0; v < nv; ++v) out.strength[v] = static_cast<float>(std::fabs(r0[v]));
  if (options.analysis == ScaleSpaceOptions::Analysis::Cylindrical)
    analyze_cylindrical(surface, options, out, progress);
  else
    analyze_surface(surface, r0, options, out, progress);
  return out;
}

std::vector<std::uint32_t> removal_priority(const ScaleSpace& space) {
  // One key per vertex, rank in the high bits, then persistence, then strength; sorted stably from
  // index order, which breaks the ties.
  struct Keyed {
    std::uint64_t key;
    std::uint32_t vertex;
  };
  std::vector<Keyed> keyed(space.rank.size());
  for (std::size_t v = 0; v < keyed.size(); ++v)
    keyed[v] = {std::uint64_t(std::uint16_t(space.rank[v] + 1)) << 40 | std::uint64_t(space.persistence[v]) << 32 | ordered_bits(space.strength[v]),
                static_cast<std::uint32_t>(v)};
  radix_sort(keyed, 56, [](const Keyed& k) { return k.key; });
  std::vector<std::uint32_t> order(keyed.size());
  for (std::size_t i = 0; i < keyed.size(); ++i) order[i] = keyed[i].vertex;
  return order;
}

std::uint32_t count_features_at(const ScaleSpace& space, int scale, const std::vector<std::uint8_t>& alive) {
  std::uint32_t n = 0;
  for (std::size_t v = 0; v < space.featureMask.size(); ++v) n += alive[v] && ((space.featureMask[v] >> scale) & 1);
  return n;
}

}  // namespace texmesh
