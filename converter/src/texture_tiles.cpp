#include "texture_tiles.h"

#include <algorithm>
#include <atomic>
#include <fstream>

#include "feature_stats.h"
#include "texmesh/jpeg_codec.h"
#include "jpeg_ladder.h"
#include "parallel.h"
#include "progressive_stream.h"
#include "rate_distortion_tables.h"
#include "texmesh/image_scale.h"
#include "tile_previews.h"
#include "texmesh/image_io.h"
#include "texmesh/user_error.h"
#include "texmesh/uv_coverage.h"

namespace texmesh {
namespace fs = std::filesystem;
namespace {

constexpr std::uint8_t kOpaqueAlpha = 250;  // bakers write 254 for "opaque" as often as 255

}  // namespace

Pixels opaque_pixels(Pixels in) {
  if (in.channels == 1 || in.channels == 3) return in;  // nothing to drop: no copy of the texture
  Pixels out;
  out.width = in.width;
  out.height = in.height;
  out.channels = in.channels <= 2 ? 1 : 3;
  out.data.resize(std::size_t(in.width) * std::size_t(in.height) * std::size_t(out.channels));
  const std::size_t n = std::size_t(in.width) * std::size_t(in.height);
  for (std::size_t i = 0; i < n; ++i)
    for (int k = 0; k < out.channels; ++k) out.data[i * std::size_t(out.channels) + std::size_t(k)] = in.data[i * std::size_t(in.channels) + std::size_t(k)];
  return out;
}

namespace {

// JPEG has no alpha. Dropping it changes nothing a glTF viewer shows when every material using the
// texture is opaque (alphaMode OPAQUE ignores alpha), or when every texel the UVs reach is opaque anyway;
// a blended material whose UVs reach transparent texels needs the user's word (--drop-alpha).
void check_alpha(const Pixels& px, const TextureImage& image, const std::vector<float>& texcoords, const std::vector<std::uint32_t>& triangles,
                 bool blended, bool drop_alpha, Progress& progress) {
  if (px.channels != 2 && px.channels != 4) return;
  const std::vector<std::uint8_t> reached = texels_reached(px.width, px.height, texcoords, triangles);
  std::size_t transparent = 0, reached_count = 0;
  for (std::size_t i = 0; i < reached.size(); ++i) {
    if (!reached[i]) continue;
    ++reached_count;
    transparent += px.data[i * std::size_t(px.channels) + std::size_t(px.channels - 1)] < kOpaqueAlpha;
  }
  const std::string name = image.path.string();
  if (transparent == 0) {
    progress.notice(name + ": alpha channel dropped (JPEG has none); every one of the " + std::to_string(reached_count) + " texels the UVs reach is opaque");
  } else if (!blended) {
    progress.notice(name + ": alpha channel dropped (JPEG has none); the materials using it are opaque, so viewers ignore it (" +
                    std::to_string(transparent) + " of " + std::to_string(reached_count) + " reached texels are transparent)");
  } else if (!drop_alpha) {
    throw InputError(name, 0,
                     std::to_string(transparent) + " of the texels the UVs reach are transparent, a blended material uses them, and JPEG has no alpha",
                     Remedy{"tiles.dropAlpha", "to drop it anyway"});
  } else {
    progress.notice(name + ": alpha channel dropped although " + std::to_string(transparent) + " reached texels are transparent, as tiles.dropAlpha asks");
  }
}

void write_bytes(const fs::path& path, const std::vector<std::uint8_t>& bytes) {
  std::ofstream out(path, std::ios::binary);
  out.write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
  if (!out) throw UserError(path.string() + ": cannot write");
}

LadderJob ladder_job(const TextureDraft& d, const TileOptions& o, const fs::path& bundle, WorkerLimit* limit) {
  LadderJob job;
  job.pixels = &d.pixels;
  job.grid = d.grid;
  job.qualities = d.record.qualities;
  job.used = d.used;
  job.folder = bundle;
  job.tileUri = d.record.tileUri;
  job.tablesUri = d.record.jpegTablesUri;
  job.packUri = d.record.packUri;
  job.separateFiles = o.separateFiles;
  job.packs = o.packs;
  job.threads = o.threads;
  job.weights = &d.weights;
  job.limit = limit;
  return job;
}

// Each used tile's distortion at the fallback a client starts from: the fallback as the client shows
// it, scaled up one used tile at a time (an unused tile needs no figure), the tiles shared between cores.
std::vector<double> fallback_distortions(const TextureDraft& d, const TileOptions& o) {
  const TileGrid& grid = d.grid;
  const Pixels& px = d.pixels;
  std::vector<double> fallback(std::size_t(grid.count()), 0.0);
  std::atomic<std::size_t> next_tile{0};
  run_side_by_side(std::size_t(hardware_threads(o.threads)), [&](std::size_t) {
    RectangleError error(px, d.weights);
    for (std::size_t t; (t = next_tile++) < fallback.size();) {
      if (!d.used[t]) continue;
      const int x = int(t % std::size_t(grid.columns)), y = int(t / std::size_t(grid.columns));
      const std::vector<std::uint8_t> shown =
          scale_bilinear_rect(d.fallbackShown, d.fallbackWidth, d.fallbackHeight, px.channels, px.width, px.height, grid.x0(x), grid.y0(y), grid.w(x), grid.h(y));
      error.select(grid.x0(x), grid.y0(y), grid.w(x), grid.h(y));
      fallback[t] = error(shown.data());
    }
  });
  return fallback;
}

}  // namespace

std::vector<int> quality_ladder(const TileOptions& o) {
  std::vector<int> ladder = o.ladder;
  if (ladder.empty())
    for (int q = 10; q <= 100; q += 5) ladder.push_back(q);
  return ladder;
}

// The progressive tiles' coding: quality 100's tables, or a JPEG source's own, so the stream ends at
// the source itself rather than re-quantising it (a JPEG texture re-encoded with its own tables loses
// almost nothing, with any other tables much: docs/streaming.md).
StripCoding stream_coding(const TextureImage& image) {
  StripCoding coding;
  if (image.format != "jpeg") return coding;
  std::ifstream in(image.path, std::ios::binary);
  std::vector<std::uint8_t> head(std::size_t(1) << 20);
  in.read(reinterpret_cast<char*>(head.data()), std::streamsize(head.size()));
  head.resize(std::size_t(in.gcount()));
  try {
    coding.tables = jpeg_quant_tables(head);
  } catch (const std::runtime_error&) {
    // Its tables lie past the first MiB (a large metadata block): quality 100's serve.
  }
  return coding;
}

TextureDraft draft_texture(const TextureImage& image, const TriangleMesh& mesh, const std::vector<std::size_t>& primitives, bool blended,
                           const TileOptions& o, const fs::path& bundle, const std::string& stem, const std::string& tiles_folder, Progress& progress,
                           WorkerLimit* ladder_workers) {
  const std::vector<int> ladder = quality_ladder(o);
  progress.begin("decoding " + image.path.filename().string(), 0);
  Pixels source = load_pixels(image);
  progress.end();

  // The finest level (the scan's own triangles) tells which tiles and texels are in use.
  progress.begin("used tiles", 0);
  std::vector<std::uint32_t> triangles;
  for (std::size_t p : primitives) triangles.insert(triangles.end(), mesh.primitives[p].indices.begin(), mesh.primitives[p].indices.end());
  check_alpha(source, image, mesh.texcoords, triangles, blended, o.dropAlpha, progress);
  TextureDraft d;
  d.pixels = opaque_pixels(std::move(source));
  const Pixels& px = d.pixels;
  d.grid = plan_tile_grid(px.width, px.height, o.grid);
  TiledTexture& rec = d.record;
  rec.width = std::uint32_t(px.width);
  rec.height = std::uint32_t(px.height);
  rec.tileWidth = std::uint32_t(d.grid.tileWidth);
  rec.tileHeight = std::uint32_t(d.grid.tileHeight);
  rec.columns = std::uint32_t(d.grid.columns);
  rec.rows = std::uint32_t(d.grid.rows);
  rec.qualities = ladder;
  if (o.separateFiles) rec.tileUri = tiles_folder + "/q{q}/{x}_{y}.jpg";
  rec.jpegTablesUri = tiles_folder + "/q{q}/tables.jpg";
  if (o.packs) rec.packUri = tiles_folder + "/q{q}.pack";
  d.used = tiles_reached(rec, mesh.texcoords, triangles);
  d.tilesFolder = tiles_folder;
  if (o.progressive) d.streamCoding = stream_coding(image);
  progress.end();

  progress.begin("texel weights", 0);
  d.weights = texel_weights(px.width, px.height, mesh.texcoords, mesh.positions, triangles, o.surfaceWeights, o.threads);
  progress.end();

  // The core's texture: the whole image, reduced, as one ordinary JPEG.
  progress.begin("fallback texture", 100);
  const Pixels reduced = resize_to_fit(px, o.fallbackSize, [&](int done, int rows) {
    if (done == rows || done % 256 == 0) progress.advance(std::uint64_t(done) * 100 / std::uint64_t(rows));
  });
  JpegEncoder encoder;
  const std::vector<std::uint8_t> jpeg =
      encoder.encode({reduced.data.data(), reduced.width, reduced.height, reduced.width * reduced.channels, reduced.channels}, o.fallbackQuality);
  d.fallbackFile = stem + ".jpg";
  write_bytes(bundle / d.fallbackFile, jpeg);
  d.fallbackShown = decode_jpeg(jpeg, px.channels, d.fallbackWidth, d.fallbackHeight);
  progress.end();
  progress.begin("fallback distortions", 0);
  d.fallbackDistortions = fallback_distortions(d, o);
  progress.end();
  // The ladder last: beside the levels it has one core until they are done and every core after, and
  // the longest parallel work is best at the end, where nothing else is left to share the cores with.
  d.ladder = encode_ladder(ladder_job(d, o, bundle, ladder_workers), progress);
  return d;
}

TextureTiling finish_texture(TextureDraft d, const LodSet& lods, const std::vector<std::size_t>& primitives, const TileOptions& o,
                             const fs::path& bundle, const std::string& stem, Progress& progress) {
  const std::vector<int>& ladder = d.record.qualities;
  const Pixels& px = d.pixels;
  const TileGrid& grid = d.grid;
  TextureTiling out;
  out.record = d.record;
  TiledTexture& rec = out.record;
  out.fallbackFile = d.fallbackFile;
  out.fallbackWidth = d.fallbackWidth;
  out.fallbackHeight = d.fallbackHeight;
  // A tile is used when a triangle of any level reaches it (spec, usedTiles): a coarse triangle can span
  // a gutter its finer triangles leave, and a client showing that level needs the tile. The draft
  // encoded the tiles the finest level reaches; the few a coarser one adds are encoded now.
  progress.begin("used tiles (coarser levels)", 0);
  out.tables.used = d.used;
  for (std::size_t l = 0; l + 1 < lods.levels.size(); ++l) {
    std::vector<std::uint32_t> coarse;
    for (std::size_t p : primitives) coarse.insert(coarse.end(), lods.levels[l].indices[p].begin(), lods.levels[l].indices[p].end());
    const std::vector<std::uint8_t> reached = tiles_reached(rec, lods.mesh.texcoords, coarse);
    for (std::size_t t = 0; t < reached.size(); ++t) out.tables.used[t] |= reached[t];
  }
  progress.end();
  std::vector<std::size_t> now_used;
  for (std::size_t t = 0; t < out.tables.used.size(); ++t)
    if (out.tables.used[t] && !d.used[t]) now_used.push_back(t);
  if (!now_used.empty()) {
    d.used = out.tables.used;
    encode_more_tiles(ladder_job(d, o, bundle, nullptr), now_used, d.ladder, progress);
    d.fallbackDistortions = fallback_distortions(d, o);
  }
  out.tables.sizes = std::move(d.ladder.sizes);
  out.decodedStreams = std::move(d.ladder.decodedStreams);
  // Per level: which vertices of this texture it has, their statistics, and the Gamma table.
  progress.begin("quality tables (eq. 5)", lods.levels.size());
  const QualityRule base{o.quality, o.qualityLow, o.qualityHigh, o.deltaQ < 0 ? double(o.qualityHigh - o.qualityLow) : o.deltaQ};
  const std::size_t levels = lods.levels.size();
  const Pixels preview_base = o.previews ? resize_to_fit(px, 1024) : Pixels{};
  for (std::size_t k = 0; k < levels; ++k) {
    const LodLevelInfo& level = lods.levels[k];
    std::vector<std::uint8_t> mine(level.vertexCount, 0);
    for (std::size_t p : primitives)
      for (std::uint32_t v : level.indices[p]) mine[v] = 1;
    std::vector<std::uint32_t> vertices;
    for (std::uint32_t v = 0; v < level.vertexCount; ++v)
      if (mine[v]) vertices.push_back(v);
    const FeatureStats stats = feature_statistics(grid, lods.mesh.texcoords, vertices, out.tables.used);
    QualityRule rule = base;
    // Q_i rises toward finer scales: the finest level gets --quality, each coarser one a step less.
    const double q = std::max<double>(o.qualityLow, o.quality - double(o.qualityStep) * double(levels - 1 - k));
    rule.defaultQuality = ladder[quality_index(0.5, 0.5, {int(q), o.qualityLow, o.qualityHigh, 0}, ladder)];
    const GammaLookup gamma = gamma_table(stats, rule, ladder, out.tables.sizes, out.tables.used, o.gammaFirst, o.gammaStep, o.gammaCount);

    TileScale scale;
    scale.defaultQuality = rule.defaultQuality;
    scale.qualityRange = {o.qualityLow, o.qualityHigh};
    scale.deltaQ = rule.deltaQ;
    scale.meanEta = stats.meanEta;
    scale.featurePoints = stats.points;
    scale.gamma.first = o.gammaFirst;
    scale.gamma.step = o.gammaStep;
    scale.gamma.count = o.gammaCount;
    rec.scales.push_back(scale);
    out.tables.scales.push_back({stats.counts, gamma.totalSizes, gamma.qualities});

    if (o.previews) {
      std::vector<double> quality_value(std::size_t(grid.count()));
      for (std::size_t t = 0; t < quality_value.size(); ++t)
        quality_value[t] = double(ladder[quality_index(stats.eta[t], stats.meanEta, rule, ladder)] - o.qualityLow) /
                           std::max(1, o.qualityHigh - o.qualityLow);
      const std::string level_tag = "_L" + std::to_string(k);
      write_tile_preview(bundle / "previews" / (stem + "_density" + level_tag + ".png"), preview_base, grid, stats.eta, out.tables.used);
      write_tile_preview(bundle / "previews" / (stem + "_quality" + level_tag + ".png"), preview_base, grid, quality_value, out.tables.used);
    }
    progress.advance(k + 1);
  }
  progress.end();

  // What each tile costs the picture at each quality, and at the fallback a client starts from.
  progress.begin("rate-distortion tables", 0);
  out.tables.rd = rate_distortion_tables(out.tables.sizes, d.ladder.distortions, d.fallbackDistortions, out.tables.used, ladder.size(), o.lambdaCount);
  RateDistortion rd;
  rd.weighting = o.surfaceWeights ? "surface" : "texel";
  rd.mipLevels = kDistortionMipLevels;
  for (float w : d.weights) rd.coveredTexels += w > 0;
  rd.lambda.count = std::uint32_t(out.tables.rd->lambdas.size());
  rec.rateDistortion = rd;
  progress.end();

  // A texture no triangle reaches has no tile to stream (and a stream needs a strip).
  if (o.progressive && std::find(out.tables.used.begin(), out.tables.used.end(), 1) != out.tables.used.end()) {
    progress.begin("progressive tiles", 0);
    StreamJob job;
    job.pixels = &px;
    job.grid = grid;
    job.used = out.tables.used;
    job.weights = &d.weights;
    job.fallbackDistortions = d.fallbackDistortions;
    job.coding = d.streamCoding;
    job.threads = o.threads;
    StreamFile file = stream_file(build_progressive_stream(job), d.tilesFolder + "/stream.bin");
    write_bytes(bundle / file.record.uri, file.bytes);
    rec.progressive = std::move(file.record);
    out.tables.progressive = std::move(file.tables);
    progress.end();
  }
  return out;
}

}  // namespace texmesh
