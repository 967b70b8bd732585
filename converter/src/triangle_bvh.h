// Nearest-point queries on a triangle surface: a bounding-volume hierarchy of four children a node and
// up to four triangles a leaf, whose four boxes or four triangles one query tests together (vector
// lanes), answering the exact distance.
#pragma once

#include <cstdint>
#include <vector>

namespace texmesh {

class TriangleBvh {
 public:
  TriangleBvh(const std::vector<float>& positions, const std::vector<std::uint32_t>& triangles);
  static constexpr std::uint32_t kNoTriangle = 0xFFFFFFFFu;
  // Distance from p to the nearest point of the surface. `nearest`, in: a triangle whose distance bounds
  // the search (the answer for a nearby point, which prunes most of the tree) or kNoTriangle; out: the
  // triangle the distance is to (an index of this hierarchy's own).
  double distance(const double p[3], std::uint32_t& nearest) const;
  double distance(const double p[3]) const {
    std::uint32_t none = kNoTriangle;
    return distance(p, none);
  }

  // Each child of a node is a box and either another node or a leaf of up to four triangles; a lane
  // without a child has an empty box (lo +inf, hi -inf), so its distance is infinite.
  struct alignas(64) Node {
    float lo[3][4], hi[3][4];  // [axis][child]
    std::uint32_t first[4];    // a leaf's block of corners, or the child node
    std::uint32_t count[4];    // a leaf's triangles; 0 for a child node (or no child)
  };
  // A leaf's triangles, one a lane; a lane without one is NaN, which is never nearer than anything.
  struct alignas(32) LeafCorners {
    float xyz[3][3][4];  // [corner][axis][lane]
  };

 private:
  std::vector<LeafCorners> leaves_;  // triangle 4 * b + lane of this hierarchy is leaves_[b]'s lane
  std::vector<Node> nodes_;          // the root first; empty for a surface without triangles
};

}  // namespace texmesh
