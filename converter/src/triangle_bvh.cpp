#include "triangle_bvh.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>

#include "instruction_sets.h"
#include "morton_code.h"
#include "radix_sort.h"

namespace texmesh {
namespace {

// The binary hierarchy the four-wide one is made from.
struct BinaryNode {
  float lo[3], hi[3];
  std::uint32_t first, count;  // leaf: triangles [first, first + count); inner: count = 0, children first, first + 1
};

constexpr std::uint32_t kLeafSize = 4;

// The triangles sorted by the Morton code of their centroid (`order` receives them in that order), then
// split top-down at the highest bit in which a node's first and last codes differ: each node is a cell
// of the cube's regular subdivision, so its box stays tight, and finding the split is a binary search.
// Triangles whose codes are all equal, and nodes of at most two leaves' worth, are split at the
// middle. A linear-time sort and no pass over a node's triangles to split it: a few times faster to
// build than median splits along the widest axis, and as fast to query on scans.
std::vector<BinaryNode> morton_split_tree(const std::vector<float>& positions, const std::vector<std::uint32_t>& triangles,
                                          std::vector<std::uint32_t>& order) {
  const std::size_t nt = triangles.size() / 3;
  std::vector<float> centroids(3 * nt);
  for (std::size_t t = 0; t < nt; ++t)
    for (int d = 0; d < 3; ++d)
      centroids[3 * t + std::size_t(d)] = (positions[3 * std::size_t(triangles[3 * t]) + std::size_t(d)] + positions[3 * std::size_t(triangles[3 * t + 1]) + std::size_t(d)] +
                                           positions[3 * std::size_t(triangles[3 * t + 2]) + std::size_t(d)]) / 3.0f;
  const MortonGrid grid(centroids);
  std::vector<std::pair<std::uint64_t, std::uint32_t>> keyed(nt);
  for (std::size_t t = 0; t < nt; ++t) keyed[t] = {grid.code(centroids[3 * t], centroids[3 * t + 1], centroids[3 * t + 2]), std::uint32_t(t)};
  radix_sort(keyed, MortonGrid::kBits, [](const std::pair<std::uint64_t, std::uint32_t>& k) { return k.first; });
  struct Task {
    std::uint32_t node, first, count;
  };
  std::vector<BinaryNode> nodes;
  nodes.reserve(nt / 2 + 1);
  nodes.push_back({});
  std::vector<Task> stack{{0, 0, static_cast<std::uint32_t>(nt)}};
  while (!stack.empty()) {
    const Task task = stack.back();
    stack.pop_back();
    if (task.count <= kLeafSize) {
      nodes[task.node].first = task.first;
      nodes[task.node].count = task.count;
      continue;
    }
    const auto begin = keyed.begin() + task.first, end = begin + task.count;
    auto mid = begin + task.count / 2;
    // A few triangles are halved instead, so that leaves come full: a bit would often cut five into
    // one and four.
    if (const std::uint64_t differ = begin->first ^ (end - 1)->first; differ != 0 && task.count > 2 * kLeafSize) {
      const std::uint64_t bit = std::uint64_t(1) << (63 - std::countl_zero(differ));
      mid = std::partition_point(begin, end, [bit](const auto& k) { return (k.first & bit) == 0; });
    }
    const auto split = static_cast<std::uint32_t>(mid - keyed.begin());
    const auto left = static_cast<std::uint32_t>(nodes.size());
    nodes[task.node].first = left;
    nodes[task.node].count = 0;
    nodes.push_back({});
    nodes.push_back({});
    stack.push_back({left, task.first, split - task.first});
    stack.push_back({left + 1, split, task.first + task.count - split});
  }
  order.resize(nt);
  for (std::size_t i = 0; i < nt; ++i) order[i] = keyed[i].second;
  return nodes;
}

// Each node's box bottom-up (children come after their parent): a leaf's from its corners, an inner
// node's the union of its children's.
void fit_boxes(std::vector<BinaryNode>& nodes, const std::vector<float>& positions, const std::vector<std::uint32_t>& triangles,
               const std::vector<std::uint32_t>& order) {
  for (std::size_t n = nodes.size(); n-- > 0;) {
    BinaryNode& node = nodes[n];
    for (int d = 0; d < 3; ++d) node.lo[d] = INFINITY, node.hi[d] = -INFINITY;
    if (node.count > 0 || nodes.size() == 1) {  // a leaf (the root alone is one)
      for (std::uint32_t i = node.first; i < node.first + node.count; ++i)
        for (int k = 0; k < 3; ++k) {
          const float* v = &positions[3 * std::size_t(triangles[3 * std::size_t(order[i]) + std::size_t(k)])];
          for (int d = 0; d < 3; ++d) node.lo[d] = std::min(node.lo[d], v[d]), node.hi[d] = std::max(node.hi[d], v[d]);
        }
      continue;
    }
    for (const BinaryNode* child : {&nodes[node.first], &nodes[node.first + 1]})
      for (int d = 0; d < 3; ++d) node.lo[d] = std::min(node.lo[d], child->lo[d]), node.hi[d] = std::max(node.hi[d], child->hi[d]);
  }
}

// Four-wide nodes from the binary tree: each takes its binary node's grandchildren (a child that is a
// leaf stands for itself), so the tree is half as deep and one query's box tests come four at a time.
// A leaf's lane refers to the block add_leaf(leaf) returns; blocks come in the order a search meets them.
template <typename AddLeaf>
std::vector<TriangleBvh::Node> four_wide(const std::vector<BinaryNode>& binary, AddLeaf&& add_leaf) {
  std::vector<TriangleBvh::Node> nodes;
  auto empty_node = [] {
    TriangleBvh::Node n{};
    for (int d = 0; d < 3; ++d)
      for (int c = 0; c < 4; ++c) n.lo[d][c] = INFINITY, n.hi[d][c] = -INFINITY;
    return n;
  };
  auto set_lane = [](TriangleBvh::Node& n, int lane, const BinaryNode& b, std::uint32_t first) {
    for (int d = 0; d < 3; ++d) n.lo[d][lane] = b.lo[d], n.hi[d][lane] = b.hi[d];
    n.first[lane] = first;
    n.count[lane] = b.count;
  };
  nodes.reserve(binary.size() / 3 + 1);
  nodes.push_back(empty_node());
  if (binary.size() == 1) {  // a surface of at most kLeafSize triangles
    set_lane(nodes[0], 0, binary[0], add_leaf(binary[0]));
    return nodes;
  }
  struct Task {
    std::uint32_t binary, node;
  };
  std::vector<Task> stack{{0, 0}};
  while (!stack.empty()) {
    const Task task = stack.back();
    stack.pop_back();
    const BinaryNode& b = binary[task.binary];
    int lane = 0;
    for (std::uint32_t child : {b.first, b.first + 1}) {
      if (binary[child].count > 0) {
        set_lane(nodes[task.node], lane++, binary[child], add_leaf(binary[child]));
        continue;
      }
      for (std::uint32_t grandchild : {binary[child].first, binary[child].first + 1}) {
        const BinaryNode& g = binary[grandchild];
        if (g.count > 0) {
          set_lane(nodes[task.node], lane++, g, add_leaf(g));
          continue;
        }
        const auto index = static_cast<std::uint32_t>(nodes.size());
        set_lane(nodes[task.node], lane++, g, index);
        nodes.push_back(empty_node());
        stack.push_back({grandchild, index});
      }
    }
  }
  return nodes;
}

// The vector helpers below have internal linkage and are inlined into each instruction set's copy of
// the search, so how a vector argument or result would be passed between translation units (which
// GCC warns depends on AVX) never arises. The search's own calls pass their results by reference:
// clang refuses a call returning a 32-byte vector in the copy built without AVX.
#pragma GCC diagnostic ignored "-Wpsabi"
using DoubleLanes = double __attribute__((vector_size(32)));
using FloatLanes = float __attribute__((vector_size(16)));
using Mask = long long __attribute__((vector_size(32)));

[[gnu::always_inline]] inline DoubleLanes widened(const float lanes[4]) {
  FloatLanes f;
  std::memcpy(&f, lanes, sizeof f);
  return __builtin_convertvector(f, DoubleLanes);
}

// The squared distance from p to each child's box, as the scalar test max(lo - p, p - hi, 0) per axis
// would give it (floats widened exactly, the same operations in the same order).
[[gnu::always_inline]] inline void box_distances2(const TriangleBvh::Node& n, const DoubleLanes p[3], DoubleLanes& d2) {
  d2 = DoubleLanes{0, 0, 0, 0};
  for (int d = 0; d < 3; ++d) {
    const DoubleLanes below = widened(n.lo[d]) - p[d], above = p[d] - widened(n.hi[d]);
    DoubleLanes x = below > above ? below : above;
    x = x > 0 ? x : DoubleLanes{0, 0, 0, 0};
    d2 += x * x;
  }
}

struct Lanes3 {
  DoubleLanes v[3];
};

[[gnu::always_inline]] inline Lanes3 operator-(const Lanes3& a, const Lanes3& b) { return {{a.v[0] - b.v[0], a.v[1] - b.v[1], a.v[2] - b.v[2]}}; }
[[gnu::always_inline]] inline DoubleLanes dot(const Lanes3& a, const Lanes3& b) { return a.v[0] * b.v[0] + a.v[1] * b.v[1] + a.v[2] * b.v[2]; }
[[gnu::always_inline]] inline Lanes3 select(Mask m, const Lanes3& a, const Lanes3& b) { return {{m ? a.v[0] : b.v[0], m ? a.v[1] : b.v[1], m ? a.v[2] : b.v[2]}}; }

// The squared distance from p to each of a leaf's four triangles: Ericson's closest point on a triangle
// (Real-Time Collision Detection, 5.1.5), its seven regions tested in his order and their points
// formed as he forms them, all lanes at once. A degenerate triangle can give NaN (its zero area divides),
// which the search never takes for nearer.
[[gnu::always_inline]] inline void leaf_distances2(const TriangleBvh::LeafCorners& leaf, const DoubleLanes p[3], DoubleLanes& out) {
  Lanes3 corner[3];
  for (int k = 0; k < 3; ++k)
    for (int d = 0; d < 3; ++d) corner[k].v[d] = widened(leaf.xyz[k][d]);
  const Lanes3 &a = corner[0], &b = corner[1], &c = corner[2], pp{{p[0], p[1], p[2]}};
  const Lanes3 ab = b - a, ac = c - a, ap = pp - a, bp = pp - b, cp = pp - c;
  const DoubleLanes d1 = dot(ab, ap), d2 = dot(ac, ap), d3 = dot(ab, bp), d4 = dot(ac, bp), d5 = dot(ab, cp), d6 = dot(ac, cp);
  const DoubleLanes vc = d1 * d4 - d3 * d2, vb = d5 * d2 - d1 * d6, va = d3 * d6 - d5 * d4;
  const DoubleLanes zero = {0, 0, 0, 0};
  // The closest point is base + e1 * s + ac * t: a corner's region has s = t = 0, an edge's t = 0.
  const Mask at_a = (d1 <= 0) & (d2 <= 0);
  const Mask at_b = ~at_a & (d3 >= 0) & (d4 <= d3);
  Mask done = at_a | at_b;
  const Mask on_ab = ~done & (vc <= 0) & (d1 >= 0) & (d3 <= 0);
  done |= on_ab;
  const Mask at_c = ~done & (d6 >= 0) & (d5 <= d6);
  done |= at_c;
  const Mask on_ac = ~done & (vb <= 0) & (d2 >= 0) & (d6 <= 0);
  done |= on_ac;
  const Mask on_bc = ~done & (va <= 0) & ((d4 - d3) >= 0) & ((d5 - d6) >= 0);
  done |= on_bc;
  const Mask on_edge = on_ab | on_ac | on_bc;
  DoubleLanes numerator = on_ab ? d1 : (on_ac ? d2 : d4 - d3);
  DoubleLanes denominator = on_ab ? d1 - d3 : (on_ac ? d2 - d6 : (d4 - d3) + (d5 - d6));
  numerator = on_edge ? numerator : zero;  // no division by what another region's lanes hold
  denominator = on_edge ? denominator : DoubleLanes{1, 1, 1, 1};
  const DoubleLanes along_edge = numerator / denominator;
  const DoubleLanes inverse_area = DoubleLanes{1, 1, 1, 1} / (va + vb + vc);
  const Lanes3 base = select(at_b | on_bc, b, select(at_c, c, a));
  const Lanes3 e1 = select(on_bc, c - b, select(on_ac, ac, ab));
  const DoubleLanes s = done ? (on_edge ? along_edge : zero) : vb * inverse_area;
  const DoubleLanes t = done ? zero : vc * inverse_area;
  const Lanes3 q{{base.v[0] + e1.v[0] * s + ac.v[0] * t, base.v[1] + e1.v[1] * s + ac.v[1] * t, base.v[2] + e1.v[2] * s + ac.v[2] * t}};
  const Lanes3 delta = pp - q;
  out = dot(delta, delta);
}

// A leaf's triangles nearer than `best`: best and nearest become the nearest of them. (A function, not
// a lambda: a lambda in the search would be built for the default instruction set alone.)
[[gnu::always_inline]] inline void search_leaf(const TriangleBvh::LeafCorners* leaves, std::uint32_t block, const DoubleLanes p[3], double& best,
                                               std::uint32_t& nearest) {
  DoubleLanes d;
  leaf_distances2(leaves[block], p, d);
  for (std::uint32_t lane = 0; lane < 4; ++lane)
    if (d[lane] < best) best = d[lane], nearest = 4 * block + lane;
}

// The search, nearest child first; a child is entered only while its box is nearer than the best
// triangle so far. Each pushed child carries its box's distance, so popping it needs no second test.
TEXMESH_FOR_EACH_X86_LEVEL double nearest_distance2(const TriangleBvh::Node* nodes, const TriangleBvh::LeafCorners* leaves, std::size_t leaf_count,
                                                    const double p[3], std::uint32_t& nearest) {
  const DoubleLanes point[3] = {{p[0], p[0], p[0], p[0]}, {p[1], p[1], p[1], p[1]}, {p[2], p[2], p[2], p[2]}};
  double best = INFINITY;
  // The hint's whole leaf bounds the search (a NaN from a degenerate triangle bounds nothing).
  const std::uint32_t hint = nearest;
  nearest = TriangleBvh::kNoTriangle;
  if (hint != TriangleBvh::kNoTriangle && hint / 4 < leaf_count) search_leaf(leaves, hint / 4, point, best, nearest);
  struct Entry {
    double d2;
    std::uint32_t first, count;  // count 0: a node
  };
  // Each node popped pushes at most four: three more entries a level. A binary split takes at least
  // one more bit of the 63-bit codes or halves the triangles, so the binary tree is at most 63 + 31
  // deep and the four-wide one 47: 1 + 3 * 47 entries.
  Entry stack[1 + 3 * 47];
  int top = 0;
  stack[top++] = {0.0, 0, 0};
  while (top > 0) {
    const Entry e = stack[--top];
    if (e.d2 >= best) continue;
    if (e.count > 0) {
      search_leaf(leaves, e.first, point, best, nearest);
      continue;
    }
    const TriangleBvh::Node& n = nodes[e.first];
    DoubleLanes d;
    box_distances2(n, point, d);
    Entry hits[4];
    int count = 0;
    for (int lane = 0; lane < 4; ++lane) {
      if (!(d[lane] < best)) continue;
      if (n.count[lane] > 0) {  // a leaf at once: the bound it gives prunes the nodes pushed next
        search_leaf(leaves, n.first[lane], point, best, nearest);
        continue;
      }
      // Insertion, farthest first: the nearest is pushed last and popped next.
      int k = count++;
      for (; k > 0 && hits[k - 1].d2 < d[lane]; --k) hits[k] = hits[k - 1];
      hits[k] = {d[lane], n.first[lane], n.count[lane]};
    }
    for (int k = 0; k < count; ++k) stack[top++] = hits[k];
  }
  return best;
}

}  // namespace

TriangleBvh::TriangleBvh(const std::vector<float>& positions, const std::vector<std::uint32_t>& triangles) {
  if (triangles.size() < 3) return;
  std::vector<std::uint32_t> order;
  std::vector<BinaryNode> binary = morton_split_tree(positions, triangles, order);
  fit_boxes(binary, positions, triangles, order);
  leaves_.reserve(binary.size() / 2 + 1);
  nodes_ = four_wide(binary, [&](const BinaryNode& leaf) {
    LeafCorners block;
    for (int k = 0; k < 3; ++k)
      for (int d = 0; d < 3; ++d)
        for (std::uint32_t lane = 0; lane < 4; ++lane)
          block.xyz[k][d][lane] = lane < leaf.count ? positions[3 * std::size_t(triangles[3 * std::size_t(order[leaf.first + lane]) + std::size_t(k)]) + std::size_t(d)]
                                                    : NAN;
    leaves_.push_back(block);
    return static_cast<std::uint32_t>(leaves_.size() - 1);
  });
}

double TriangleBvh::distance(const double p[3], std::uint32_t& nearest) const {
  // A NaN coordinate is inside no box and at no distance (and would make every box test pass,
  // the lanes without a child included).
  if (nodes_.empty() || std::isnan(p[0]) || std::isnan(p[1]) || std::isnan(p[2])) return INFINITY;
  return std::sqrt(nearest_distance2(nodes_.data(), leaves_.data(), leaves_.size(), p, nearest));
}

}  // namespace texmesh
