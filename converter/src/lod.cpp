#include "texmesh/lod.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "decimation.h"
#include "level_queue.h"
#include "lod_beside.h"
#include "parallel.h"
#include "radix_sort.h"
#include "scale_space.h"
#include "surface_distance.h"
#include "surface_topology.h"

namespace texmesh {
namespace {

// The scale whose feature set (vertices of rank >= i) is closest in size to the level's surface.
int equivalent_scale(const ScaleSpace& space, std::size_t level_surface_vertices, int at_least) {
  int best = at_least;
  double best_gap = std::numeric_limits<double>::infinity();
  for (int i = std::max(1, at_least); i < int(space.sigmas.size()); ++i) {
    std::size_t persistent = 0;
    for (std::int16_t r : space.rank) persistent += r >= i;
    const double gap = std::fabs(double(persistent) - double(level_surface_vertices));
    if (gap < best_gap) best_gap = gap, best = i;
  }
  return best;
}

// Within what the prefix rule fixes, order for locality: each level's block of new vertices in the order
// its triangles first use them (each coarser level's triangles are in vertex-cache order already, the
// finest in the input's). GPUs fetch less, and delta codecs (EXT_meshopt_compression, gzip) find
// neighbouring data next to each other.
void number_blocks_by_first_use(LodSet& lods) {
  const std::size_t nv = lods.mesh.vertexCount();
  std::vector<std::uint32_t> new_index(nv, 0xFFFFFFFFu);
  std::uint32_t next = 0, block_start = 0;
  for (const LodLevelInfo& level : lods.levels) {
    for (const auto& indices : level.indices)
      for (std::uint32_t v : indices)
        if (v >= block_start && new_index[v] == 0xFFFFFFFFu) new_index[v] = next++;
    for (std::uint32_t v = block_start; v < level.vertexCount; ++v)
      if (new_index[v] == 0xFFFFFFFFu) new_index[v] = next++;  // not reached: every block vertex is used by its level
    block_start = level.vertexCount;
  }
  std::vector<std::uint32_t> old_of(nv);
  for (std::uint32_t v = 0; v < nv; ++v) old_of[new_index[v]] = v;
  auto permute = [&](std::vector<float>& a, std::size_t k) {
    if (a.empty()) return;
    std::vector<float> r(a.size());
    for (std::size_t i = 0; i < nv; ++i)
      for (std::size_t c = 0; c < k; ++c) r[i * k + c] = a[std::size_t(old_of[i]) * k + c];
    a.swap(r);
  };
  permute(lods.mesh.positions, 3);
  permute(lods.mesh.normals, 3);
  permute(lods.mesh.texcoords, 2);
  permute(lods.mesh.colors, 3);
  std::vector<std::int16_t> rank(nv);
  for (std::size_t i = 0; i < nv; ++i) rank[i] = lods.vertexRank[old_of[i]];
  lods.vertexRank.swap(rank);
  for (LodLevelInfo& level : lods.levels)
    for (auto& indices : level.indices)
      for (std::uint32_t& v : indices) v = new_index[v];
}

}  // namespace

LodSet build_lods(const TriangleMesh& mesh, const LodOptions& options, Progress& progress, const std::function<void()>& decimation_begins) {
  return build_lods_beside(mesh, options, progress, decimation_begins, nullptr);
}

LodSet build_lods_beside(const TriangleMesh& mesh, const LodOptions& options, Progress& progress, const std::function<void()>& decimation_begins,
                         WorkerLimit* shared_cores) {
  progress.begin("surface topology", 0);
  const SurfaceTopology surface = build_surface_topology(mesh, options.threads);
  progress.end();

  ScaleSpaceOptions ss;
  ss.analysis = options.analysis == LodOptions::Analysis::Cylindrical ? ScaleSpaceOptions::Analysis::Cylindrical
                                                                      : ScaleSpaceOptions::Analysis::Surface;
  ss.axis = options.axis;
  ss.sigmas = options.sigmas;
  ss.scales = options.scales;
  ss.windowSigmas = options.windowSigmas;
  ss.threads = options.threads;
  const ScaleSpace space = analyze_scale_space(surface, ss, progress);

  // The error meter needs only the original surface (the finest level is the mesh's own triangles): it is
  // built on another thread while decimation runs on this one, which then orders each level for the
  // vertex cache and measures it as it is saved.
  std::vector<std::uint32_t> original;
  for (const Primitive& p : mesh.primitives) original.insert(original.end(), p.indices.begin(), p.indices.end());
  // Decimation's own core is its caller's. When the caller's work shares the others, decimation keeps to
  // its core (more of them would only slow that work: decimation waits on memory, and so does the
  // ladder); else its other workers take the cores the queue's measurement (urgent turns) leaves.
  WorkerLimit other_cores(std::max(1, hardware_threads(options.threads) - 1));
  LevelQueue saved_levels(mesh.positions, std::move(original), options.errorSamples, options.threads, shared_cores ? shared_cores : &other_cores);

  DecimationOptions dec;
  dec.targets = options.targets;
  dec.maxError = options.maxError;
  dec.threads = shared_cores ? 1 : options.threads;
  if (decimation_begins) decimation_begins();
  const Decimation decimation = decimate(mesh, surface, removal_priority(space), dec, progress,
                                         [&](std::size_t level, DecimatedLevel& saved) { saved_levels.add(level, std::move(saved.indices)); },
                                         &other_cores);

  // Rank order: vertices used by more levels first; within a level's block, the later a vertex stopped
  // being used, the earlier it comes.
  const std::size_t nv = mesh.vertexCount();
  // As one key per vertex (levels, then last use, each inverted so that more comes first), sorted stably
  // from index order, which breaks the ties. A last use is a collapse count, below 2^32, or "still used".
  const std::uint32_t most_levels = nv ? *std::max_element(decimation.levelsUsed.begin(), decimation.levelsUsed.end()) : 0;
  auto later_first = [](std::uint64_t last_use) {
    constexpr std::uint64_t kEnd = (std::uint64_t(1) << 33) - 1;
    return last_use == std::numeric_limits<std::uint64_t>::max() ? 0 : kEnd - std::min<std::uint64_t>(last_use, 0xFFFFFFFFu);
  };
  struct Keyed {
    std::uint64_t key;
    std::uint32_t vertex;
  };
  std::vector<Keyed> keyed(nv);
  for (std::size_t v = 0; v < nv; ++v)
    keyed[v] = {std::uint64_t(most_levels - decimation.levelsUsed[v]) << 33 | later_first(decimation.lastUse[v]), static_cast<std::uint32_t>(v)};
  radix_sort(keyed, 33 + bits_for(std::uint64_t(most_levels) + 1), [](const Keyed& k) { return k.key; });
  std::vector<std::uint32_t> order(nv);
  for (std::size_t i = 0; i < nv; ++i) order[i] = keyed[i].vertex;
  std::vector<std::uint32_t> new_index(nv);
  for (std::uint32_t i = 0; i < nv; ++i) new_index[order[i]] = i;

  LodSet out;
  out.sigmas = space.sigmas;
  out.featureCounts = space.featureCounts;
  auto reorder = [&](const std::vector<float>& in, std::size_t k) {
    std::vector<float> r(in.size());
    for (std::size_t i = 0; i < nv; ++i)
      for (std::size_t c = 0; c < k; ++c) r[i * k + c] = in[std::size_t(order[i]) * k + c];
    return r;
  };
  out.mesh.positions = reorder(mesh.positions, 3);
  out.mesh.normals = reorder(mesh.normals, 3);
  if (!mesh.texcoords.empty()) out.mesh.texcoords = reorder(mesh.texcoords, 2);
  if (!mesh.colors.empty()) out.mesh.colors = reorder(mesh.colors, 3);
  out.vertexRank.resize(nv);
  for (std::size_t i = 0; i < nv; ++i) out.vertexRank[i] = space.rank[surface.surfaceOf[order[i]]];

  // Everything about the levels but their error and (coarser levels) triangle order first, while the
  // queue's thread finishes what it still has.
  const std::size_t levels = decimation.levels.size();
  int scale_floor = 0;
  std::vector<LodLevelInfo> finest_first;
  for (std::size_t l = 0; l < levels; ++l) {
    const DecimatedLevel& d = decimation.levels[l];
    LodLevelInfo info;
    info.triangleCount = d.triangles;
    info.vertexCount = static_cast<std::uint32_t>(
        std::count_if(decimation.levelsUsed.begin(), decimation.levelsUsed.end(), [&](std::uint32_t u) { return u >= l + 1; }));
    if (l == 0)
      for (const auto& prim : d.indices) {
        info.indices.emplace_back(prim.size());
        for (std::size_t i = 0; i < prim.size(); ++i) info.indices.back()[i] = new_index[prim[i]];
      }
    // The surface vertices the level uses (its indices are the queue's by now: the levels are nested, so
    // those are the vertices used by at least l + 1 levels).
    std::vector<std::uint8_t> alive(surface.vertexCount(), 0);
    for (std::size_t v = 0; v < nv; ++v)
      if (decimation.levelsUsed[v] >= l + 1) alive[surface.surfaceOf[v]] = 1;
    const std::size_t surface_vertices = std::size_t(std::count(alive.begin(), alive.end(), 1));
    info.scale = l == 0 ? 0 : equivalent_scale(space, surface_vertices, scale_floor);
    scale_floor = info.scale;
    info.sigma = space.sigmas[std::size_t(info.scale)];
    info.featurePointCount = count_features_at(space, info.scale, alive);
    finest_first.push_back(std::move(info));
  }
  out.levels.assign(std::make_move_iterator(finest_first.rbegin()), std::make_move_iterator(finest_first.rend()));

  progress.begin("level error and vertex-cache order", levels);
  std::vector<QueuedLevel> queued = saved_levels.finish(levels, progress);
  // Sampled distances are noisy, and a finer level's triangulation can sample farther from the original
  // than a coarser one's: each level reports at least what its finer levels report. The errors are then
  // monotone (spec rule 3), and a client that chooses a level by them never gets one farther off than
  // the figure it chose by. (out.levels is coarsest first; queued finest first.)
  for (std::size_t l = 1; l < levels; ++l) {
    LodLevelInfo& info = out.levels[levels - 1 - l];
    const LodLevelInfo& finer = out.levels[levels - l];
    info.errorMax = std::max(queued[l].error.max, finer.errorMax);
    info.errorRms = std::max(queued[l].error.rms, finer.errorRms);
    info.indices = std::move(queued[l].cacheOrder);
    for (auto& prim : info.indices)
      for (std::uint32_t& v : prim) v = new_index[v];
    progress.advance(l + 1);
  }
  progress.end();
  progress.begin("numbering vertices level by level", 0);
  number_blocks_by_first_use(out);
  progress.end();
  out.mesh.primitives = mesh.primitives;
  for (std::size_t p = 0; p < out.mesh.primitives.size(); ++p) out.mesh.primitives[p].indices = out.levels.back().indices[p];
  return out;
}

}  // namespace texmesh
