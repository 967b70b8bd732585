#include "triangulate.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numeric>

namespace texmesh {
namespace {

struct Polygon {
  std::vector<float> positions;
  std::vector<std::uint32_t> corners;
};

// A polygon in the plane z = 0 (or x = c when `on_x`), corners in the given order.
Polygon planar(const std::vector<std::pair<double, double>>& pts, bool on_x = false) {
  Polygon p;
  for (const auto& [a, b] : pts) {
    if (on_x) p.positions.insert(p.positions.end(), {1.5f, float(a), float(b)});
    else p.positions.insert(p.positions.end(), {float(a), float(b), 0.0f});
    p.corners.push_back(std::uint32_t(p.corners.size()));
  }
  return p;
}

double shoelace(const std::vector<std::pair<double, double>>& pts) {
  double a = 0;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const auto& [x0, y0] = pts[i];
    const auto& [x1, y1] = pts[(i + 1) % pts.size()];
    a += x0 * y1 - x1 * y0;
  }
  return a / 2;
}

// Signed areas of the triangles in the polygon's plane; a correct triangulation of a simple polygon has
// all of them with the polygon's sign, summing to its area.
std::vector<double> triangle_areas(const std::vector<std::pair<double, double>>& pts, const std::vector<std::uint32_t>& tris) {
  std::vector<double> out;
  for (std::size_t t = 0; t < tris.size(); t += 3) {
    const auto& a = pts[tris[t]];
    const auto& b = pts[tris[t + 1]];
    const auto& c = pts[tris[t + 2]];
    out.push_back(((b.first - a.first) * (c.second - a.second) - (b.second - a.second) * (c.first - a.first)) / 2);
  }
  return out;
}

void expect_exact_cover(const std::vector<std::pair<double, double>>& pts, bool on_x = false) {
  const Polygon p = planar(pts, on_x);
  std::vector<std::uint32_t> tris;
  ASSERT_EQ(triangulate_polygon(p.corners, p.positions, tris), pts.size() - 2);
  const double area = shoelace(pts);
  const auto areas = triangle_areas(pts, tris);
  for (double a : areas) EXPECT_GT(a * area, 0) << "a triangle is flipped or degenerate";
  EXPECT_NEAR(std::accumulate(areas.begin(), areas.end(), 0.0), area, 1e-9 * std::fabs(area) + 1e-12);
}

TEST(Triangulate, ConvexQuad) { expect_exact_cover({{0, 0}, {1, 0}, {1, 1}, {0, 1}}); }

TEST(Triangulate, ConcaveLShape) { expect_exact_cover({{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}}); }

TEST(Triangulate, ConcaveClockwiseComb) {
  // A comb with 8 teeth, written clockwise; a fan from any corner would cover the gaps.
  std::vector<std::pair<double, double>> pts = {{0, 0}};
  for (int i = 0; i < 8; ++i) {
    pts.push_back({2.0 * i, 3});
    pts.push_back({2.0 * i + 1, 3});
    pts.push_back({2.0 * i + 1, 1});
    pts.push_back({2.0 * i + 2, 1});
  }
  pts.push_back({16, 0});
  expect_exact_cover(pts);
}

TEST(Triangulate, ConcaveStarInAnotherPlane) {
  std::vector<std::pair<double, double>> pts;
  for (int i = 0; i < 24; ++i) {
    const double r = i % 2 ? 0.4 : 1.0, a = 2 * M_PI * i / 24;
    pts.push_back({r * std::cos(a), r * std::sin(a)});
  }
  expect_exact_cover(pts, true);
}

TEST(Triangulate, PolygonWrittenSeveralTimesOverIsOneTurn) {
  Polygon p = planar({{0, 0}, {1, 0}, {1, 1}, {0, 1}});
  std::vector<std::uint32_t> corners;
  for (int i = 0; i < 117; ++i) corners.push_back(std::uint32_t(i % 4));
  corners.push_back(0);  // ends part-way into another turn
  std::vector<std::uint32_t> tris;
  EXPECT_EQ(triangulate_polygon(corners, p.positions, tris), 2u);
}

TEST(Triangulate, ClosingDuplicateAndConsecutiveRepeatsDropped) {
  Polygon p = planar({{0, 0}, {1, 0}, {1, 1}});
  const std::vector<std::uint32_t> corners = {0, 1, 1, 2, 0};
  std::vector<std::uint32_t> tris;
  EXPECT_EQ(triangulate_polygon(corners, p.positions, tris), 1u);
}

TEST(Triangulate, DegenerateCollinearPolygonStillTerminates) {
  Polygon p = planar({{0, 0}, {1, 0}, {2, 0}, {3, 0}, {4, 0}});
  std::vector<std::uint32_t> tris;
  EXPECT_EQ(triangulate_polygon(p.corners, p.positions, tris), 3u);
}

TEST(Triangulate, SelfIntersectingBowtieTerminatesWithTwoTriangles) {
  Polygon p = planar({{0, 0}, {1, 1}, {1, 0}, {0, 1}});
  std::vector<std::uint32_t> tris;
  EXPECT_EQ(triangulate_polygon(p.corners, p.positions, tris), 2u);
}

}  // namespace
}  // namespace texmesh
