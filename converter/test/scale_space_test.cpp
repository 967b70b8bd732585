#include "scale_space.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "mesh_fixtures.h"
#include "scale_space_1d.h"
#include "texmesh/user_error.h"

namespace texmesh {
namespace {

// --- one dimension: the Fig. 4.2 behaviour ---

std::vector<double> random_signal(std::mt19937& rng, int n) {
  std::normal_distribution<double> noise(0, 0.05);
  std::uniform_real_distribution<double> phase(0, 6.3);
  const double p1 = phase(rng), p2 = phase(rng), p3 = phase(rng);
  std::vector<double> s(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) s[std::size_t(i)] = std::sin(i * 0.05 + p1) + 0.5 * std::sin(i * 0.31 + p2) + 0.25 * std::sin(i * 1.1 + p3) + noise(rng);
  return s;
}

TEST(ScaleSpace1D, ZeroCrossingsNeverRiseWithSigma) {
  std::vector<double> sigmas;
  for (double s = 0.6; s < 30; s *= 1.25) sigmas.push_back(s);
  std::vector<std::vector<double>> kernels;
  for (double s : sigmas) kernels.push_back(log_kernel(s, window_half_width(s, kFullWindow)));
  std::mt19937 rng(42);
  int steps = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const auto signal = random_signal(rng, 256);
    for (Ends ends : {Ends::Wrap, Ends::Mirror}) {
      int previous = 1 << 30;
      for (std::size_t k = 0; k < sigmas.size(); ++k) {
        const auto response = convolve(signal, kernels[k], ends);
        double peak = 0;
        for (double v : response) peak = std::max(peak, std::fabs(v));
        const int crossings = count_zero_crossings(response, peak * 1e-9, ends == Ends::Wrap);
        ASSERT_LE(crossings, previous) << "trial " << trial << " sigma " << sigmas[k];
        previous = crossings;
        ++steps;
      }
    }
  }
  EXPECT_GT(steps, 1000);
}

TEST(ScaleSpace1D, CrossingsFallFromFineToCoarseLikeFig42) {
  // 36 samples of a signal with structure at several sizes, as in the paper's figure: the count drops.
  std::vector<double> s(36);
  for (int i = 0; i < 36; ++i) s[std::size_t(i)] = std::sin(i * 0.9) + 0.6 * std::sin(i * 0.35) + 0.3 * std::cos(i * 2.3);
  std::vector<int> counts;
  for (double sigma : {0.0, 1.0, 2.0, 3.0, 5.0}) {
    const auto r = sigma == 0 ? convolve(s, {1, -2, 1}, Ends::Mirror) : convolve(s, log_kernel(sigma, window_half_width(sigma, kFullWindow)), Ends::Mirror);
    counts.push_back(count_zero_crossings(r));
  }
  for (std::size_t i = 1; i < counts.size(); ++i) EXPECT_LE(counts[i], counts[i - 1]);
  EXPECT_GT(counts.front(), counts.back());
}

TEST(ScaleSpace1D, KernelsAreNormalisedAndTheLaplacianIsExactOnQuadratics) {
  const auto g = gaussian_kernel(3.0, window_half_width(3.0, kFullWindow));
  double sum = 0, var = 0;
  const int h = int(g.size() / 2);
  for (int i = -h; i <= h; ++i) sum += g[std::size_t(i + h)], var += g[std::size_t(i + h)] * i * i;
  EXPECT_NEAR(sum, 1.0, 1e-12);
  EXPECT_NEAR(var, 9.0, 1e-2) << "the discrete Gaussian's variance is t = sigma^2 (less the truncated tails)";
  std::vector<double> quadratic(101);
  for (int i = 0; i < 101; ++i) quadratic[std::size_t(i)] = 0.5 * (i - 50) * (i - 50);
  const auto r = convolve(quadratic, log_kernel(3.0, window_half_width(3.0, kFullWindow)), Ends::Mirror);
  EXPECT_NEAR(r[50], 1.0, 1e-9);
  EXPECT_EQ(window_half_width(10.0, 1.4), 14) << "the paper's window: 1.4 sigma to each side";
}

// --- surfaces ---

ScaleSpace analyze(const TriangleMesh& mesh, ScaleSpaceOptions options = {}) {
  SilentProgress progress;
  return analyze_scale_space(build_surface_topology(mesh), options, progress);
}

// exp(-tau L) x by explicit steps x <- x - dt L x in double, L = I - W: slow, plainly right for small dt.
std::vector<double> diffused_by_small_steps(const SurfaceTopology& t, double tau, double dt) {
  std::vector<double> x(t.positions.begin(), t.positions.end()), next(x.size());
  for (double done = 0; done < tau - 1e-12; done += dt)
    for (std::size_t v = 0; v < t.vertexCount(); ++v) {
      const std::uint32_t b = t.offsets[v], e = t.offsets[v + 1];
      for (std::size_t d = 0; d < 3; ++d) {
        double mean = 0;
        for (std::uint32_t k = b; k < e; ++k) mean += x[3 * std::size_t(t.neighbors[k]) + d];
        next[3 * v + d] = b == e ? x[3 * v + d] : x[3 * v + d] - dt * (x[3 * v + d] - mean / (e - b));
      }
      if (v + 1 == t.vertexCount()) x.swap(next);
    }
  return x;
}

// Every scale comes from one shared series, each with its own time: each must be the diffusion for
// that time from the original surface, not from the scale before it nor for a neighbour's time.
TEST(SurfaceScaleSpace, EachScaleIsTheSurfaceDiffusedForItsOwnTime) {
  const SurfaceTopology t =
      build_surface_topology(test::height_grid(24, [](double x, double y) { return 0.05 * std::sin(7 * x) * std::cos(5 * y) + 0.01 * std::sin(31 * y); }));
  const std::vector<double> taus{2, 9, 40};
  SilentProgress progress;
  const std::vector<std::vector<float>> smoothed = smoothed_along_normals(t, taus, 1, progress);
  ASSERT_EQ(smoothed.size(), taus.size());
  for (std::size_t i = 0; i < taus.size(); ++i) {
    const std::vector<double> reference = diffused_by_small_steps(t, taus[i], 1e-3);
    double largest_shift = 0, worst = 0;
    for (std::size_t v = 0; v < t.vertexCount(); ++v) {
      double along = 0, own = 0;
      for (std::size_t d = 0; d < 3; ++d) along += reference[3 * v + d] * t.normals[3 * v + d], own += double(t.positions[3 * v + d]) * t.normals[3 * v + d];
      largest_shift = std::max(largest_shift, std::fabs(along - own));
      worst = std::max(worst, std::fabs(double(smoothed[i][v]) - along));
    }
    ASSERT_GT(largest_shift, 1e-3) << "tau " << taus[i] << " moves the surface";
    EXPECT_LT(worst, 2e-3 * largest_shift) << "tau " << taus[i];
  }
}

TEST(SurfaceScaleSpace, SmoothingIsTheSameOnOneThreadAsOnTwo) {
  const SurfaceTopology t = build_surface_topology(test::height_grid(100, [](double x, double y) { return 0.02 * std::sin(13 * x + 3 * y); }));
  SilentProgress progress;
  EXPECT_EQ(smoothed_along_normals(t, {2, 16, 64}, 1, progress), smoothed_along_normals(t, {2, 16, 64}, 2, progress));
}

// A stop asked while the threads smooth ends every one of them (none left waiting at a meeting) and
// reaches the caller.
TEST(SurfaceScaleSpace, AStopAskedDuringSmoothingEndsEveryThread) {
  struct StopAtTerm final : Progress {
    std::uint64_t last = 0;
    void begin(std::string_view, std::uint64_t) override {}
    void advance(std::uint64_t done) override {
      last = done;
      if (done == 5) throw Cancelled();
    }
    void end() override {}
    void notice(std::string_view) override {}
  } progress;
  const SurfaceTopology t = build_surface_topology(test::height_grid(100, [](double x, double) { return 0.02 * std::sin(13 * x); }));
  ASSERT_GE(t.vertexCount(), 2u * 4096u) << "large enough for two threads";
  EXPECT_THROW(smoothed_along_normals(t, {2, 16, 64}, 2, progress), Cancelled);
  EXPECT_EQ(progress.last, 5u) << "no term is reported after the stop";
}

TEST(SurfaceScaleSpace, AFlatSurfaceHasNoFeaturePoints) {
  const ScaleSpace s = analyze(test::height_grid(40, [](double, double) { return 0.0; }));
  for (std::uint32_t c : s.featureCounts) EXPECT_EQ(c, 0u);
  for (std::int16_t r : s.rank) EXPECT_EQ(r, -1);
}

// The distance of x from the nearest inflection line of sin(2 pi x / wavelength), in wavelengths.
double from_inflection(double x, double wavelength) {
  const double t = std::fmod(x / (wavelength / 2), 1.0);
  return std::min(t, 1 - t) / 2;
}

TEST(SurfaceScaleSpace, FeaturePointsOfAWaveLieOnItsInflectionLines) {
  const double wavelength = 0.25;
  const TriangleMesh mesh = test::height_grid(80, [&](double x, double) { return 0.02 * std::sin(2 * M_PI * x / wavelength); });
  const ScaleSpace s = analyze(mesh);
  const SurfaceTopology t = build_surface_topology(mesh);
  std::size_t near = 0, features = 0;
  for (std::size_t v = 0; v < t.vertexCount(); ++v) {
    const double x = t.positions[3 * v];
    // Away from the boundary, at scales 1 to 3 (sigma up to 2 edges; beyond, sigma nears the wavelength).
    if (x < 0.1 || x > 0.9 || (s.featureMask[v] & 0b1110) == 0) continue;
    ++features;
    near += from_inflection(x, wavelength) < 0.06;
  }
  ASSERT_GT(features, 50u);
  EXPECT_GT(double(near) / double(features), 0.9) << near << " of " << features;
}

TEST(SurfaceScaleSpace, RanksAreHighestScaleAndPriorityRemovesLowRanksFirst) {
  const TriangleMesh mesh = test::height_grid(40, [](double x, double y) { return 0.03 * std::sin(9 * x) * std::cos(7 * y) + 0.005 * std::sin(61 * x); });
  const ScaleSpace s = analyze(mesh);
  ASSERT_EQ(s.sigmas.size(), s.featureCounts.size());
  for (std::size_t i = 1; i < s.sigmas.size(); ++i) EXPECT_GT(s.sigmas[i], s.sigmas[i - 1]);
  for (std::size_t v = 0; v < s.rank.size(); ++v) {
    if (s.rank[v] < 0) {
      EXPECT_EQ(s.featureMask[v], 0u);
      continue;
    }
    EXPECT_TRUE((s.featureMask[v] >> s.rank[v]) & 1);
    EXPECT_EQ(s.featureMask[v] >> (s.rank[v] + 1), 0u) << "rank is the highest scale";
  }
  const auto order = removal_priority(s);
  for (std::size_t i = 1; i < order.size(); ++i) EXPECT_LE(s.rank[order[i - 1]], s.rank[order[i]]);
}

TEST(CylindricalScaleSpace, RipplesAlongTheAxisGiveFeaturesOnTheirInflections) {
  const double wavelength = 0.25;
  const TriangleMesh mesh = test::seamed_cylinder(96, 96, [&](double, double y) { return 0.5 + 0.02 * std::sin(2 * M_PI * y / wavelength); });
  ScaleSpaceOptions options;
  options.analysis = ScaleSpaceOptions::Analysis::Cylindrical;
  options.axis = 1;
  options.windowSigmas = kFullWindow;
  const ScaleSpace s = analyze(mesh, options);
  const SurfaceTopology t = build_surface_topology(mesh);
  std::size_t near = 0, features = 0;
  for (std::size_t v = 0; v < t.vertexCount(); ++v) {
    const double y = t.positions[3 * v + 1];
    if (y < 0.1 || y > 0.9 || (s.featureMask[v] & 0b1110) == 0) continue;
    ++features;
    near += from_inflection(y, wavelength) < 0.06;
  }
  ASSERT_GT(features, 50u);
  EXPECT_GT(double(near) / double(features), 0.9) << near << " of " << features;
  // The paper's narrower window runs too, and finds the same structure at the finest scales.
  options.windowSigmas = 1.4;
  const ScaleSpace paper = analyze(mesh, options);
  EXPECT_GT(paper.featureCounts[1], 0u);
}

}  // namespace
}  // namespace texmesh
