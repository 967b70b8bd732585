#include "bundle_rules.h"

#include "progressive_rules.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <fstream>
#include <map>
#include <optional>
#include <span>
#include <thread>

#include "texmesh/accessor_data.h"
#include "texmesh/bundle_uri.h"
#include "texmesh/jpeg_codec.h"
#include "texmesh/level_reader.h"
#include "texmesh/rate_distortion.h"
#include "texmesh/tile_addressing.h"
#include "texmesh/tile_tables.h"
#include "texmesh/user_error.h"
#include "texmesh/uv_coverage.h"

namespace texmesh {
namespace {

namespace fs = std::filesystem;

std::string level_ptr(std::size_t k) { return kExtensionPointer + "/levels/" + std::to_string(k); }
std::string texture_ptr(std::size_t t) { return kExtensionPointer + "/textures/" + std::to_string(t); }

bool valid_accessor(const tinygltf::Model& m, int a) { return a >= 0 && std::size_t(a) < m.accessors.size(); }

// Rule 3: the level records are ordered coarsest first.
void check_order(const StreamingExtension& ext, RuleSink& sink) {
  for (std::size_t k = 1; k < ext.levels.size(); ++k) {
    const Level &a = ext.levels[k - 1], &b = ext.levels[k];
    const std::string at = level_ptr(k);
    if (b.vertexCount <= a.vertexCount) sink.add(3, at + "/vertexCount", "must exceed the coarser level's " + std::to_string(a.vertexCount));
    if (b.triangleCount <= a.triangleCount) sink.add(3, at + "/triangleCount", "must exceed the coarser level's " + std::to_string(a.triangleCount));
    if (b.scale > a.scale) sink.add(3, at + "/scale", "must not exceed the coarser level's " + std::to_string(a.scale));
    if (b.error.max > a.error.max) sink.add(3, at + "/geometricError/max", "must not exceed the coarser level's");
    if (b.error.rms > a.error.rms) sink.add(3, at + "/geometricError/rms", "must not exceed the coarser level's");
  }
}

// Rules 4 and 5: blocks add up to each prefix; indices stay inside it and sum to triangleCount.
// Returns whether every level reads, so that rule 7 can compare.
bool check_blocks_and_indices(const tinygltf::Model& m, const StreamingExtension& ext, RuleSink& sink) {
  bool readable = true;
  const auto& names0 = ext.levels.front().vertices;
  std::uint32_t previous = 0;
  for (std::size_t k = 0; k < ext.levels.size(); ++k) {
    const Level& l = ext.levels[k];
    const std::string at = level_ptr(k);
    if (!l.vertices.count("POSITION")) sink.add(4, at + "/vertices", "has no POSITION block");
    bool same = l.vertices.size() == names0.size();
    for (const auto& [name, accessor] : l.vertices) same = same && names0.count(name);
    if (!same) sink.add(4, at + "/vertices", "must name the same attributes as level 0");
    for (const auto& [name, accessor] : l.vertices) {
      if (!valid_accessor(m, accessor)) {
        sink.add(4, at + "/vertices/" + name, "accessor " + std::to_string(accessor) + " does not exist");
        readable = false;
        continue;
      }
      const std::size_t count = m.accessors[std::size_t(accessor)].count;
      if (l.vertexCount > previous && count != l.vertexCount - previous)
        sink.add(4, at + "/vertices/" + name, "block of " + std::to_string(count) + " vertices; levels up to " + std::to_string(k) + " then hold " +
                                                  std::to_string(previous + count) + ", not vertexCount " + std::to_string(l.vertexCount));
    }
    previous = l.vertexCount;
    std::uint64_t triangles = 0;
    for (std::size_t p = 0; p < l.primitives.size(); ++p) {
      const std::string pp = at + "/primitives/" + std::to_string(p);
      const LevelPrimitive& prim = l.primitives[p];
      if (prim.material < 0 || std::size_t(prim.material) >= m.materials.size()) sink.add(5, pp + "/material", "material " + std::to_string(prim.material) + " does not exist");
      if (!valid_accessor(m, prim.indices)) {
        sink.add(5, pp + "/indices", "accessor " + std::to_string(prim.indices) + " does not exist");
        readable = false;
        continue;
      }
      std::vector<std::uint32_t> indices;
      try {
        indices = read_index_accessor(m, prim.indices);
      } catch (const UserError& e) {
        sink.add(5, pp + "/indices", e.what());
        readable = false;
        continue;
      }
      if (indices.size() % 3) sink.add(5, pp + "/indices", std::to_string(indices.size()) + " indices are not whole triangles");
      triangles += indices.size() / 3;
      const auto worst = std::max_element(indices.begin(), indices.end());
      if (worst != indices.end() && *worst >= l.vertexCount) {
        sink.add(5, pp + "/indices", "index " + std::to_string(*worst) + " at position " + std::to_string(worst - indices.begin()) +
                                         " reaches past the level's " + std::to_string(l.vertexCount) + " vertices");
        readable = false;
      }
    }
    if (triangles != l.triangleCount) sink.add(5, at + "/triangleCount", std::to_string(l.triangleCount) + ", but the primitives hold " + std::to_string(triangles));
  }
  return readable;
}

bool draco_compressed(const tinygltf::Primitive& p) { return p.extensions.count("KHR_draco_mesh_compression") > 0; }

// Rule 7: the core mesh shows the fallback level.
void check_core(const tinygltf::Model& m, const StreamingExtension& ext, bool levels_readable, RuleSink& sink) {
  const Level& shown = ext.levels[std::size_t(ext.fallbackLevel)];
  const tinygltf::Mesh& mesh = m.meshes[std::size_t(ext.mesh)];
  const std::string at = "/meshes/" + std::to_string(ext.mesh) + "/primitives";
  if (mesh.primitives.size() != shown.primitives.size()) {
    sink.add(7, at, std::to_string(mesh.primitives.size()) + " primitives, but fallback level " + std::to_string(ext.fallbackLevel) + " has " +
                        std::to_string(shown.primitives.size()));
    return;
  }
  LevelGeometry geometry;
  bool have_geometry = false;
  if (levels_readable) {
    try {
      geometry = read_level_geometry(m, ext, std::size_t(ext.fallbackLevel));
      have_geometry = true;
    } catch (const UserError& e) {
      sink.add(7, level_ptr(std::size_t(ext.fallbackLevel)), e.what());
    }
  }
  for (std::size_t p = 0; p < mesh.primitives.size(); ++p) {
    const tinygltf::Primitive& core = mesh.primitives[p];
    const std::string pp = at + "/" + std::to_string(p);
    if (core.material != shown.primitives[p].material)
      sink.add(7, pp + "/material", "material " + std::to_string(core.material) + ", but the fallback level's primitive has " + std::to_string(shown.primitives[p].material));
    if (!valid_accessor(m, core.indices)) continue;
    const std::size_t expected = valid_accessor(m, shown.primitives[p].indices) ? m.accessors[std::size_t(shown.primitives[p].indices)].count : 0;
    if (m.accessors[std::size_t(core.indices)].count != expected)
      sink.add(7, pp + "/indices", std::to_string(m.accessors[std::size_t(core.indices)].count / 3) + " triangles, but the fallback level's primitive has " +
                                       std::to_string(expected / 3));
    if (draco_compressed(core) || !have_geometry) continue;  // Draco may reorder points (spec, "Compression")
    const auto position = core.attributes.find("POSITION");
    if (position == core.attributes.end() || !valid_accessor(m, position->second)) {
      sink.add(7, pp + "/attributes/POSITION", "missing");
      continue;
    }
    try {
      if (read_float_accessor(m, position->second) != geometry.positions)
        sink.add(7, pp + "/attributes/POSITION", "differs from the fallback level's vertex prefix");
    } catch (const UserError& e) {
      sink.add(7, pp + "/attributes/POSITION", e.what());
    }
  }
}


// Rule 9: the ladder and each scale's qualities.
void check_ladder(const TiledTexture& tex, std::size_t t, std::size_t levels, RuleSink& sink) {
  const std::string at = texture_ptr(t);
  for (std::size_t k = 1; k < tex.qualities.size(); ++k)
    if (tex.qualities[k] <= tex.qualities[k - 1]) sink.add(9, at + "/qualities/" + std::to_string(k), "the ladder must ascend strictly");
  if (tex.scales.size() != levels)
    sink.add(9, at + "/scales", std::to_string(tex.scales.size()) + " scales, but the extension has " + std::to_string(levels) + " levels");
  auto in_ladder = [&](int q) { return std::find(tex.qualities.begin(), tex.qualities.end(), q) != tex.qualities.end(); };
  for (std::size_t s = 0; s < tex.scales.size(); ++s) {
    const TileScale& sc = tex.scales[s];
    const std::string sp = at + "/scales/" + std::to_string(s);
    if (!in_ladder(sc.defaultQuality)) sink.add(9, sp + "/defaultQuality", std::to_string(sc.defaultQuality) + " is not a ladder quality");
    for (int b = 0; b < 2; ++b)
      if (!in_ladder(sc.qualityRange[std::size_t(b)]))
        sink.add(9, sp + "/qualityRange/" + std::to_string(b), std::to_string(sc.qualityRange[std::size_t(b)]) + " is not a ladder quality");
    if (!(sc.qualityRange[0] <= sc.defaultQuality && sc.defaultQuality <= sc.qualityRange[1]))
      sink.add(9, sp + "/defaultQuality", "must lie within qualityRange");
    if (s > 0 && sc.defaultQuality < tex.scales[s - 1].defaultQuality) sink.add(9, sp + "/defaultQuality", "must not decrease toward finer levels");
  }
}

std::size_t ladder_index(const TiledTexture& tex, int quality) {
  return std::size_t(std::find(tex.qualities.begin(), tex.qualities.end(), quality) - tex.qualities.begin());
}

// Rule 10, rateDistortion: distortions finite and not negative (0 for unused tiles), the slopes strictly
// ascending, every row the equal-slope choice of every used tile, and its total the sum of its sizes.
void check_rate_distortion(const TiledTexture& tex, const TileTables& tables, std::size_t t, RuleSink& sink) {
  const std::string rp = texture_ptr(t) + "/rateDistortion";
  const RateDistortionTables& rd = *tables.rd;
  const std::size_t tiles = tex.tileCount(), qualities = tex.qualities.size();
  auto bad = [](float d) { return !std::isfinite(d) || d < 0; };
  for (std::size_t i = 0; i < rd.distortions.size(); ++i)
    if (bad(rd.distortions[i]) || (!tables.used[i % tiles] && rd.distortions[i] != 0)) {
      sink.add(10, rp + "/distortions", "quality index " + std::to_string(i / tiles) + ", tile " + std::to_string(i % tiles) +
                                            ": must be finite and >= 0, and 0 for an unused tile");
      return;
    }
  for (std::size_t i = 0; i < tiles; ++i)
    if (bad(rd.fallbackDistortions[i]) || (!tables.used[i] && rd.fallbackDistortions[i] != 0)) {
      sink.add(10, rp + "/fallbackDistortions", "tile " + std::to_string(i) + ": must be finite and >= 0, and 0 for an unused tile");
      return;
    }
  for (std::size_t g = 0; g < rd.lambdas.size(); ++g)
    if (!std::isfinite(rd.lambdas[g]) || !(rd.lambdas[g] > 0) || (g > 0 && !(rd.lambdas[g] > rd.lambdas[g - 1]))) {
      sink.add(10, rp + "/lambda/values", "value " + std::to_string(g) + ": the slopes must be finite, positive and strictly ascending");
      return;
    }
  for (std::size_t g = 0; g < rd.lambdas.size(); ++g) {
    std::uint64_t total = 0;
    for (std::size_t i = 0; i < tiles; ++i) {
      const std::size_t k = rd.qualities[g * tiles + i];
      const std::string where = "row " + std::to_string(g) + ", tile " + std::to_string(i) + ": ladder index " + std::to_string(k);
      if ((k >= qualities && k != kKeepFallback) || (!tables.used[i] && k != 0)) {
        sink.add(10, rp + "/lambda/qualities", where + " is neither a ladder index nor 255 (keep the fallback), or an unused tile's is not 0");
        return;
      }
      if (!tables.used[i]) continue;
      if (k != kKeepFallback) total += tables.size(k, i, tiles);
      // The choice must be the equal-slope one; a tie within rounding is accepted.
      const TileRateDistortion table{rd.distortions.data(), tables.sizes.data(), rd.fallbackDistortions.data(), qualities, tiles};
      const std::size_t best = equal_slope_index(table, i, rd.lambdas[g]);
      const double chosen = equal_slope_cost(table, i, k, rd.lambdas[g]);
      const double least = equal_slope_cost(table, i, best, rd.lambdas[g]);
      if (chosen > least + 1e-9 * std::max(1.0, std::fabs(least))) {
        sink.add(10, rp + "/lambda/qualities", where + " is not the equal-slope choice (" + std::to_string(best) + " costs less)");
        return;
      }
    }
    if (total != rd.totalSizes[g]) {
      sink.add(10, rp + "/lambda/totalSizes", "row " + std::to_string(g) + ": " + std::to_string(rd.totalSizes[g]) + " bytes, but its tiles' sizes sum to " +
                                                  std::to_string(total));
      return;
    }
  }
}

struct TileDecodeProblem {
  std::size_t tile = 0;
  std::string problem;
};

// Rule 12's decode of one quality's tiles, spliced with its tables, each at its rectangle's size: the first
// tile (in index order) that fails, if any. A tile whose spliced stream the caller decoded before (its
// fingerprint in the sorted `decoded_before`) has only its header read. Spread over the cores when there
// are enough tiles to pay for the threads (the converter's self-check waits on this).
std::optional<TileDecodeProblem> first_undecodable_tile(const TiledTexture& tex, const std::vector<std::uint8_t>& jpeg_tables,
                                                        const std::vector<std::vector<std::uint8_t>>& tiles, const std::vector<std::uint64_t>& decoded_before) {
  std::vector<std::string> problems(tiles.size());
  std::atomic<std::size_t> next{0};
  auto work = [&] {
    JpegDecoder decoder;
    for (std::size_t i; (i = next++) < tiles.size();) {
      const TileRect r = tile_rect(tex, std::uint32_t(i));
      try {
        int w = 0, h = 0;
        const std::vector<std::uint8_t> stream = splice_jpeg_tables(jpeg_tables, tiles[i]);
        if (std::binary_search(decoded_before.begin(), decoded_before.end(), stream_fingerprint(stream)))
          decoder.read_size(stream, w, h, std::uint64_t(r.width) * r.height);
        else
          decoder.check(stream, w, h, std::uint64_t(r.width) * r.height);
        if (std::uint32_t(w) != r.width || std::uint32_t(h) != r.height)
          problems[i] = "decodes to " + std::to_string(w) + "x" + std::to_string(h) + ", not " + std::to_string(r.width) + "x" + std::to_string(r.height);
      } catch (const std::exception& e) {
        problems[i] = e.what();
      }
    }
  };
  constexpr std::size_t kTilesPerThread = 32;
  const std::size_t threads = std::clamp<std::size_t>(tiles.size() / kTilesPerThread, 1, std::max(1u, std::thread::hardware_concurrency()));
  std::vector<std::thread> helpers;
  for (std::size_t t = 1; t < threads; ++t) helpers.emplace_back(work);
  work();
  for (std::thread& t : helpers) t.join();
  for (std::size_t i = 0; i < tiles.size(); ++i)
    if (!problems[i].empty()) return TileDecodeProblem{i, problems[i]};
  return std::nullopt;
}

// Rule 10: the tables against their definitions and against the stored files; rule 12 with `deep`.
// Every level's geometry, read once for all textures (nullopt: unreadable, which rules 4 and 5 report).
class LevelsOnce {
 public:
  LevelsOnce(const tinygltf::Model& m, const StreamingExtension& ext) : m_(m), ext_(ext), levels_(ext.levels.size()) {}
  const LevelGeometry* get(std::size_t l) {
    if (!levels_[l]) {
      try {
        levels_[l] = read_level_geometry(m_, ext_, l);
      } catch (const UserError&) {
        levels_[l] = LevelGeometry{};
      }
    }
    return levels_[l]->texcoords.size() == 2 * levels_[l]->vertexCount() && levels_[l]->vertexCount() ? &*levels_[l] : nullptr;
  }

 private:
  const tinygltf::Model& m_;
  const StreamingExtension& ext_;
  std::vector<std::optional<LevelGeometry>> levels_;
};

// A tile some level's triangles reach (through a material showing this texture) must be marked used: a
// client skips unused tiles, and a level would show that region in the tile's flat mean colour.
void check_used_tiles(const tinygltf::Model& m, LevelsOnce& levels, std::size_t level_count, const TiledTexture& tex, const TileTables& tables,
                      const std::string& at, RuleSink& sink) {
  auto shows_texture = [&](int material) {
    return material >= 0 && std::size_t(material) < m.materials.size() && m.materials[std::size_t(material)].pbrMetallicRoughness.baseColorTexture.index == tex.texture;
  };
  for (std::size_t l = 0; l < level_count; ++l) {
    const LevelGeometry* level = levels.get(l);
    if (!level) return;
    std::vector<std::uint32_t> triangles;
    for (const LevelGeometry::Part& part : level->primitives)
      if (shows_texture(part.material)) triangles.insert(triangles.end(), part.indices.begin(), part.indices.end());
    const std::vector<std::uint8_t> reached = tiles_reached(tex, level->texcoords, triangles);
    for (std::size_t i = 0; i < reached.size(); ++i)
      if (reached[i] && !tables.used[i]) {
        sink.add(10, at + "/usedTiles", "tile " + std::to_string(i) + " is marked unused, but level " + std::to_string(l) + "'s triangles reach it");
        return;
      }
  }
}

// Eq. 4 and 5 recomputed from the tables: eta of every used tile from featureCounts (min-max over the used
// tiles), meanEta their mean, and every row's quality index the ladder entry nearest to
// Q + (eta - Gamma_g) * dQ clamped to the bounds (a tie within 1e-9 may go either way); unused tiles sit at
// the index of `low`. A row's qualities then never rise with Gamma.
void check_eq5(const TiledTexture& tex, const TileTables& tables, const TileScale& sc, const ScaleTables& st, const std::string& sp, RuleSink& sink) {
  const std::size_t tiles = tex.tileCount();
  std::uint32_t f_min = UINT32_MAX, f_max = 0;
  std::size_t used = 0;
  for (std::size_t i = 0; i < tiles; ++i)
    if (tables.used[i]) {
      f_min = std::min(f_min, st.featureCounts[i]);
      f_max = std::max(f_max, st.featureCounts[i]);
      ++used;
    }
  std::vector<double> eta(tiles, 0.0);
  double sum = 0;
  for (std::size_t i = 0; i < tiles; ++i)
    if (tables.used[i] && f_max > f_min) sum += eta[i] = double(st.featureCounts[i] - f_min) / double(f_max - f_min);
  const double mean = used ? sum / double(used) : 0.0;
  if (std::fabs(mean - sc.meanEta) > 1e-6)
    sink.add(10, sp + "/meanEta", std::to_string(sc.meanEta) + ", but eq. 4 over featureCounts gives " + std::to_string(mean));
  const std::vector<int>& ladder = tex.qualities;
  const std::size_t low = ladder_index(tex, sc.qualityRange[0]);
  for (std::size_t g = 0; g < sc.gamma.count; ++g) {
    const double gamma = sc.gamma.first + sc.gamma.step * double(g);
    for (std::size_t i = 0; i < tiles; ++i) {
      const std::size_t stored = st.qualities[g * tiles + i];
      if (stored >= ladder.size()) return;  // reported as out of bounds
      bool fits = stored == low;
      double q = 0;
      std::size_t best = 0;
      if (tables.used[i]) {
        q = std::clamp(sc.defaultQuality + (eta[i] - gamma) * sc.deltaQ, double(sc.qualityRange[0]), double(sc.qualityRange[1]));
        double nearest = 1e300;
        for (std::size_t k = 0; k < ladder.size(); ++k)
          if (std::fabs(ladder[k] - q) < nearest) nearest = std::fabs(ladder[k] - q), best = k;
        fits = std::fabs(ladder[stored] - q) <= nearest + 1e-9;
      }
      if (!fits) {
        // The message is built only here: formatting it for every tile and row cost more than the check.
        const std::string want = tables.used[i] ? "eq. 5 gives quality " + std::to_string(q) + ", nearest ladder index " + std::to_string(best)
                                                : "ladder index " + std::to_string(low) + " (an unused tile's)";
        sink.add(10, sp + "/gamma/qualities", "row " + std::to_string(g) + ", tile " + std::to_string(i) + ": ladder index " + std::to_string(stored) + ", but " + want);
        return;
      }
    }
  }
}

// The quantisation tables of a JPEG stream's DQT segments, by table id, in the order stored (zigzag).
std::map<int, std::vector<std::uint16_t>> quant_tables(std::span<const std::uint8_t> jpeg) {
  std::map<int, std::vector<std::uint16_t>> out;
  for (std::size_t at = 2; at + 4 <= jpeg.size() && jpeg[at] == 0xFF;) {
    const std::uint8_t marker = jpeg[at + 1];
    const std::size_t length = (std::size_t(jpeg[at + 2]) << 8) | jpeg[at + 3];
    if (marker == 0xDA || marker == 0xD9 || length < 2 || at + 2 + length > jpeg.size()) break;
    if (marker == 0xDB)
      for (std::size_t p = at + 4; p < at + 2 + length;) {
        const int precision = jpeg[p] >> 4, id = jpeg[p] & 15;
        const std::size_t bytes = precision ? 128 : 64;
        if (p + 1 + bytes > at + 2 + length) break;
        std::vector<std::uint16_t>& table = out[id];
        table.clear();
        for (std::size_t i = 0; i < 64; ++i) table.push_back(precision ? std::uint16_t((jpeg[p + 1 + 2 * i] << 8) | jpeg[p + 2 + 2 * i]) : jpeg[p + 1 + i]);
        p += 1 + bytes;
      }
    at += 2 + length;
  }
  return out;
}

// A quality's tables file holds that quality's quantisation tables: the IJG (libjpeg) standard tables
// scaled to it, as any encoder given that quality writes them. Empty when it does, else what differs.
std::string quality_tables_problem(std::span<const std::uint8_t> tables_file, int quality) {
  const std::vector<std::uint8_t> grey(16 * 16 * 3, 128);
  const JpegParts reference = split_jpeg_tables(JpegEncoder().encode({grey.data(), 16, 16, 16 * 3, 3}, quality));
  const auto want = quant_tables(reference.tables), have = quant_tables(tables_file);
  if (have.empty()) return "holds no quantisation table";
  for (const auto& [id, table] : have) {
    const auto expected = want.find(id);
    if (expected == want.end()) return "holds quantisation table " + std::to_string(id) + ", which no baseline encoder writes";
    if (table != expected->second) return "holds quantisation table " + std::to_string(id) + " of another quality than " + std::to_string(quality);
  }
  return {};
}

void check_tables(const tinygltf::Model& m, LevelsOnce& levels, std::size_t level_count, const TiledTexture& tex, std::size_t t, const fs::path& folder,
                  const ValidationOptions& options, RuleSink& sink) {
  const std::string at = texture_ptr(t);
  TileTables tables;
  try {
    tables = read_tile_tables_as_stored(m, tex, t);
    if (tex.progressive) tables.progressive = read_progressive_tables(m, tex, t, tables.used, false);
  } catch (const UserError& e) {
    sink.add_reader_error(10, e.what(), at);
    return;
  }
  const std::size_t tiles = tex.tileCount();
  for (std::size_t i = 0; i < tiles; ++i)
    if (tables.used[i] > 1) {
      sink.add(10, at + "/usedTiles", "tile " + std::to_string(i) + " is marked " + std::to_string(tables.used[i]) + ", not 0 or 1");
      break;
    }
  check_used_tiles(m, levels, level_count, tex, tables, at, sink);
  for (std::size_t s = 0; s < tex.scales.size() && s < tables.scales.size(); ++s) {
    const TileScale& sc = tex.scales[s];
    const ScaleTables& st = tables.scales[s];
    const std::string sp = at + "/scales/" + std::to_string(s);
    std::uint64_t features = 0;
    for (std::uint32_t f : st.featureCounts) features += f;
    if (features != sc.featurePoints) sink.add(10, sp + "/featurePoints", std::to_string(sc.featurePoints) + ", but featureCounts sum to " + std::to_string(features));
    const std::size_t low = ladder_index(tex, sc.qualityRange[0]), high = ladder_index(tex, sc.qualityRange[1]);
    bool reported_range = false, reported_sum = false;
    for (std::size_t g = 0; g < sc.gamma.count; ++g) {
      std::uint64_t total = 0;
      for (std::size_t i = 0; i < tiles; ++i) {
        const std::size_t q = st.qualities[g * tiles + i];
        if ((q < low || q > high) && !reported_range) {
          sink.add(10, sp + "/gamma/qualities", "row " + std::to_string(g) + ", tile " + std::to_string(i) + ": ladder index " + std::to_string(q) +
                                                   " is outside the scale's bounds [" + std::to_string(low) + ", " + std::to_string(high) + "]");
          reported_range = true;
        }
        if (tables.used[i] && q < tex.qualities.size()) total += tables.size(q, i, tiles);
      }
      if (total != st.totalSizes[g] && !reported_sum && !reported_range) {
        sink.add(10, sp + "/gamma/totalSizes", "row " + std::to_string(g) + ": " + std::to_string(st.totalSizes[g]) + " bytes, but its tiles' sizes sum to " +
                                                   std::to_string(total));
        reported_sum = true;
      }
    }
    check_eq5(tex, tables, sc, st, sp, sink);
  }
  if (tables.rd) check_rate_distortion(tex, tables, t, sink);
  if (tables.progressive && tables.rd) check_progressive(tex, tables, t, folder, options, sink);
  // Stored files: tables per quality, every tile file, every pack; sizes as the table says.
  ConfinedFolder confined(folder);
  for (std::size_t k = 0; k < tex.qualities.size(); ++k) {
    const int quality = tex.qualities[k];
    const std::string tables_uri = expand_uri_template(tex.jpegTablesUri, quality);
    ++sink.result().filesChecked;
    if (file_size_or_max(confined, folder / tables_uri) == UINT64_MAX) {
      sink.add(10, at + "/jpegTablesUri", "'" + tables_uri + "' does not exist");
      return;
    }
    std::uint64_t pack_total = 0;
    for (std::size_t i = 0; i < tiles; ++i) pack_total += tables.size(k, i, tiles);
    if (!tex.packUri.empty()) {
      const std::string pack = expand_uri_template(tex.packUri, quality);
      const std::uint64_t size = file_size_or_max(confined, folder / pack);
      ++sink.result().filesChecked;
      if (size != pack_total) {
        sink.add(10, at + "/sizes", size == UINT64_MAX ? "'" + pack + "' does not exist"
                                                       : "'" + pack + "' has " + std::to_string(size) + " bytes, the sizes of quality " + std::to_string(quality) +
                                                             " sum to " + std::to_string(pack_total));
        return;
      }
    }
    if (!tex.tileUri.empty())
      for (std::size_t i = 0; i < tiles; ++i) {
        const TileRect r = tile_rect(tex, std::uint32_t(i));
        const std::string uri = expand_uri_template(tex.tileUri, quality, r.column, r.row);
        const std::uint64_t size = file_size_or_max(confined, folder / uri);
        ++sink.result().filesChecked;
        if (size != tables.size(k, i, tiles)) {
          sink.add(10, at + "/sizes", size == UINT64_MAX ? "'" + uri + "' does not exist"
                                                         : "'" + uri + "' has " + std::to_string(size) + " bytes, the table says " + std::to_string(tables.size(k, i, tiles)));
          return;
        }
      }
    if (!options.deep) continue;
    // Rule 12: every tile, spliced with its quality's tables, decodes at its rectangle's size.
    const std::vector<std::uint8_t> jpeg_tables = read_all(folder / tables_uri);
    if (const std::string why = quality_tables_problem(jpeg_tables, quality); !why.empty()) {
      sink.add(12, at + "/jpegTablesUri", "'" + tables_uri + "' " + why);
      return;
    }
    const std::vector<std::uint8_t> pack = tex.packUri.empty() ? std::vector<std::uint8_t>{} : read_all(folder / expand_uri_template(tex.packUri, quality));
    std::vector<std::vector<std::uint8_t>> tile_bytes(tiles);
    std::uint64_t offset = 0;
    for (std::size_t i = 0; i < tiles; ++i) {
      const TileRect r = tile_rect(tex, std::uint32_t(i));
      const std::uint64_t length = tables.size(k, i, tiles);
      tile_bytes[i] = pack.empty() ? read_all(folder / expand_uri_template(tex.tileUri, quality, r.column, r.row))
                                   : std::vector<std::uint8_t>(pack.begin() + std::ptrdiff_t(offset), pack.begin() + std::ptrdiff_t(offset + length));
      offset += length;
    }
    const std::optional<TileDecodeProblem> bad = first_undecodable_tile(tex, jpeg_tables, tile_bytes, options.decodedBefore);
    sink.result().tilesDecoded += bad ? bad->tile + 1 : tiles;
    if (options.checkpoint) options.checkpoint(sink.result().tilesDecoded);
    if (bad) {
      const TileRect r = tile_rect(tex, std::uint32_t(bad->tile));
      sink.add(12, at + "/sizes", "tile (" + std::to_string(r.column) + ", " + std::to_string(r.row) + ") at quality " + std::to_string(quality) + ": " + bad->problem);
      return;
    }
  }
}

}  // namespace

// The size of a file the bundle names, or UINT64_MAX when it is missing or not a regular file inside the
// bundle's folder (a link out of it, a FIFO).
std::uint64_t file_size_or_max(ConfinedFolder& folder, const fs::path& file) {
  std::uint64_t size = 0;
  return folder.problem(file, &size).empty() ? size : UINT64_MAX;
}

std::vector<std::uint8_t> read_all(const fs::path& file) {
  std::ifstream in(file, std::ios::binary | std::ios::ate);
  const std::streamoff length = in ? std::streamoff(in.tellg()) : -1;
  if (length < 0) return {};
  std::vector<std::uint8_t> bytes(static_cast<std::size_t>(length));
  in.seekg(0);
  in.read(reinterpret_cast<char*>(bytes.data()), std::streamsize(bytes.size()));
  bytes.resize(static_cast<std::size_t>(in.gcount()));
  return bytes;
}

void check_level_rules(const tinygltf::Model& m, const StreamingExtension& ext, RuleSink& sink) {
  if (ext.mesh < 0 || std::size_t(ext.mesh) >= m.meshes.size())
    sink.add(2, kExtensionPointer + "/mesh", "mesh " + std::to_string(ext.mesh) + " does not exist (the asset has " + std::to_string(m.meshes.size()) + ")");
  if (std::size_t(ext.fallbackLevel) >= ext.levels.size())
    sink.add(2, kExtensionPointer + "/fallbackLevel", std::to_string(ext.fallbackLevel) + " is not a level (there are " + std::to_string(ext.levels.size()) + ")");
  if (ext.tables >= 0 && std::size_t(ext.tables) >= m.buffers.size())
    sink.add(2, kExtensionPointer + "/tables", "buffer " + std::to_string(ext.tables) + " does not exist");
  check_order(ext, sink);
  const bool readable = check_blocks_and_indices(m, ext, sink);
  if (std::size_t(ext.fallbackLevel) < ext.levels.size() && ext.mesh >= 0 && std::size_t(ext.mesh) < m.meshes.size()) check_core(m, ext, readable, sink);
}

void check_texture_rules(const tinygltf::Model& m, const StreamingExtension& ext, const fs::path& folder, const ValidationOptions& options, RuleSink& sink) {
  LevelsOnce levels(m, ext);
  for (std::size_t t = 0; t < ext.textures.size(); ++t) {
    const TiledTexture& tex = ext.textures[t];
    const std::string at = texture_ptr(t);
    const std::size_t before = sink.result().violations.size();
    // Rule 8: the grid.
    if (tex.texture < 0 || std::size_t(tex.texture) >= m.textures.size()) sink.add(8, at + "/texture", "texture " + std::to_string(tex.texture) + " does not exist");
    if (tex.tileWidth % 16) sink.add(8, at + "/tileWidth", std::to_string(tex.tileWidth) + " is not a multiple of 16");
    if (tex.tileHeight % 16) sink.add(8, at + "/tileHeight", std::to_string(tex.tileHeight) + " is not a multiple of 16");
    if (tex.tileWidth && tex.columns != (tex.width + tex.tileWidth - 1) / tex.tileWidth)
      sink.add(8, at + "/columns", std::to_string(tex.columns) + " columns of " + std::to_string(tex.tileWidth) + " do not cover width " + std::to_string(tex.width) + " exactly");
    if (tex.tileHeight && tex.rows != (tex.height + tex.tileHeight - 1) / tex.tileHeight)
      sink.add(8, at + "/rows", std::to_string(tex.rows) + " rows of " + std::to_string(tex.tileHeight) + " do not cover height " + std::to_string(tex.height) + " exactly");
    check_ladder(tex, t, ext.levels.size(), sink);
    if (sink.result().violations.size() == before && ext.tables >= 0) check_tables(m, levels, ext.levels.size(), tex, t, folder, options, sink);
  }
}

}  // namespace texmesh
