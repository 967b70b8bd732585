// Quality per byte in texture space (issue 11): what the client's own texture loop delivers over real
// traces, against the naive choices at the same bytes.
//  - the delivered texture: replayed with the client's loop (texture_transfer.h) over a trace transport,
//    per policy; its state at 25%, 50%, 75% and 100% of the time limit, rebuilt from the tile events
//    (bytes: every request's share of its transfer time by then, failed and superseded ones included);
//  - uniform: every used tile at one ladder quality, PSNR linear in bytes between neighbouring steps
//    (the fallback at 0 bytes);
//  - one whole-image JPEG of the texture at each ladder quality, the same way;
//  - with a progressive stream in the bundle, the `progressive` policy's delivery too (the stream's tiles
//    decoded at each scan count a step leaves them at).
// Errors are measured on decoded pixels (the bundle's tile files, spliced and decoded; the fallback
// scaled up as the client shows it) against the original texture, over the texels the finest level's
// UVs reach: plain PSNR and PSNR with texels weighted by the surface they cover. The first texture only.
// With --glbs DIR, the runs of the first policy (or --glbs-policy's, e.g. progressive) whose gain at the
// limit is the median and the least are written as GLBs of the finest level for
// tests/js/screen_quality.mjs: the original texture, that policy's,
// the eq. 5 policy's in the same run, and uniform quality and one whole-image JPEG at the ladder steps
// just below and just above the run's bytes.
// Usage: bench_texture_quality BUNDLE.gltf TEXTURE TRACE... [--rate 50000] [--limit 20] [--offsets 3]
//        [--base-shares 0.3,0] [--seed 11] [--json FILE] [--glbs DIR] [--glbs-policy NAME]
// TEXMESH_BENCH_EVENTS=1 prints every run's tile events to stderr (which tile, quality, bytes, when).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <random>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "bundle_texture.h"
#include "jpeg_ladder.h"
#include "texmesh/bandwidth_trace.h"
#include "texmesh/gltf_file.h"
#include "texmesh/image_io.h"
#include "texmesh/jpeg_codec.h"
#include "texmesh/level_export.h"
#include "texmesh/level_reader.h"
#include "texmesh/progressive_tile.h"
#include "texmesh/streaming_bundle_file.h"
#include "texmesh/texture_transfer.h"
#include "texmesh/tile_addressing.h"
#include "texmesh/transport.h"
#include "tile_grid.h"

namespace {

using namespace texmesh;

// Squared error (plain and surface-weighted) of every used tile at every quality and at the fallback.
struct ErrorTables {
  std::vector<float> plainWeights, surfaceWeights;  // per texel
  double plainTotal = 0, surfaceTotal = 0;          // sums of the weights
  std::vector<double> plain, surface;               // [quality][tiles]
  std::vector<double> plainFallback, surfaceFallback;  // [tiles]
};

struct Point {
  double bytes = 0, plain = 0, surface = 0;  // PSNRs in dB
};

double psnr(double se, double weight_total) { return se > 0 ? 10 * std::log10(255.0 * 255.0 * weight_total / se) : 99; }

// PSNR of a curve of (bytes, PSNR) points at `bytes`, linear between neighbours, flat past the ends.
Point at_bytes(const std::vector<Point>& curve, double bytes) {
  Point p{bytes, curve.back().plain, curve.back().surface};
  if (bytes <= curve.front().bytes) return {bytes, curve.front().plain, curve.front().surface};
  for (std::size_t k = 1; k < curve.size(); ++k)
    if (bytes <= curve[k].bytes) {
      const double f = (bytes - curve[k - 1].bytes) / std::max(1.0, curve[k].bytes - curve[k - 1].bytes);
      return {bytes, curve[k - 1].plain + f * (curve[k].plain - curve[k - 1].plain), curve[k - 1].surface + f * (curve[k].surface - curve[k - 1].surface)};
    }
  return p;
}

struct FinalState {
  std::string trace;
  double offset = 0, gain = 0, bytes = 0;
  std::vector<int> ours, paper;  // ladder index per tile, -1 at the fallback
  std::vector<std::uint32_t> oursScans;  // the progressive policy's: scans per tile (0: see `ours`)
};

// The bundle's progressive stream, every tile's scans in order, decoded at any scan count.
struct StreamTiles {
  std::vector<std::uint8_t> file;
  const ProgressiveTiles* record = nullptr;
  const ProgressiveTables* tables = nullptr;
  std::vector<std::vector<std::span<const std::uint8_t>>> scans;  // per tile

  std::vector<std::uint8_t> decode(std::uint32_t tile, std::uint32_t n, int channels, int& w, int& h) const {
    const std::vector<std::span<const std::uint8_t>> first(scans[tile].begin(), scans[tile].begin() + n);
    return decode_jpeg(progressive_tile_jpeg(std::span<const std::uint8_t>(file).first(std::size_t(record->headerLength)), record->strips[tables->tileStrips[tile]], first),
                       channels, w, h);
  }
};

// The texture a client holds with tile t at ladder index have[t] (-1: the fallback it shows), or after
// scans[t] scans of the progressive stream when that is not 0.
Pixels assemble(const StreamingBundle& bundle, const Pixels& ref, const std::vector<std::uint8_t>& shown, const std::vector<int>& have,
                const std::vector<std::uint32_t>& scans = {}, const StreamTiles* stream = nullptr) {
  const TiledTexture& tex = bundle.ext.textures[0];
  Pixels out{ref.width, ref.height, ref.channels, shown};
  const std::size_t c = std::size_t(ref.channels);
  for (std::uint32_t t = 0; t < tex.tileCount(); ++t) {
    const bool streamed = stream && t < scans.size() && scans[t] > 0;
    if (have[t] < 0 && !streamed) continue;
    const TileRect r = tile_rect(tex, t);
    int w = 0, h = 0;
    const auto px = streamed ? stream->decode(t, scans[t], ref.channels, w, h) : bench::decode_stored_tile(bundle, std::size_t(have[t]), t, ref.channels, w, h);
    for (int y = 0; y < h; ++y)
      std::copy_n(&px[std::size_t(y) * std::size_t(w) * c], std::size_t(w) * c, &out.data[((r.y0 + std::size_t(y)) * std::size_t(ref.width) + r.x0) * c]);
  }
  return out;
}

// The finest level with `texture` in place of the tiled texture's image, as a self-contained GLB.
void write_level_glb(const std::filesystem::path& path, const tinygltf::Model& model, const StreamingBundle& bundle, const Pixels& texture) {
  const std::filesystem::path png = path.string() + ".png";
  write_png(png, texture);
  std::vector<ImageBytes> images;
  const int replaced = model.textures[std::size_t(bundle.ext.textures[0].texture)].source;
  for (std::size_t i = 0; i < model.images.size(); ++i)
    images.push_back(int(i) == replaced ? ImageBytes{bench::read_file(png), "image/png"} : ImageBytes{bench::read_file(bundle.folder / model.images[i].uri), "image/jpeg"});
  std::filesystem::remove(png);
  save_gltf(standalone_level(model, images, bundle.ext.levels.size() - 1), path, true);
}

// The median and the worst run of the first policy, each as five GLBs (see the header).
void write_glbs(const std::filesystem::path& dir, std::vector<FinalState> finals, const tinygltf::Model& model, const StreamingBundle& bundle,
                const Pixels& ref, const std::vector<std::uint8_t>& shown, const std::vector<std::pair<double, int>>& uniform_steps,
                const std::vector<std::pair<double, int>>& whole_steps, const StreamTiles* stream) {
  std::sort(finals.begin(), finals.end(), [](const FinalState& a, const FinalState& b) { return a.gain < b.gain; });
  const TiledTexture& tex = bundle.ext.textures[0];
  for (const auto& [name, run] : {std::pair{"median", finals[finals.size() / 2]}, std::pair{"worst", finals.front()}}) {
    const std::filesystem::path d = dir / name;
    std::filesystem::create_directories(d);
    // The steps around the run's bytes: the largest holding at most as many, the smallest at least as many.
    auto steps_around = [&](const std::vector<std::pair<double, int>>& steps) {
      std::pair<int, int> qs{steps.front().second, steps.back().second};
      for (const auto& [bytes, q] : steps)
        if (bytes <= run.bytes) qs.first = q;
      for (auto it = steps.rbegin(); it != steps.rend(); ++it)
        if (it->first >= run.bytes) qs.second = it->second;
      return qs;
    };
    write_level_glb(d / "reference.glb", model, bundle, ref);
    write_level_glb(d / "delivered.glb", model, bundle, assemble(bundle, ref, shown, run.ours, run.oursScans, stream));
    write_level_glb(d / "eq5.glb", model, bundle, assemble(bundle, ref, shown, run.paper));
    nlohmann::json info = {{"trace", run.trace}, {"offsetS", run.offset}, {"bytes", run.bytes}, {"gainDb", run.gain}};
    const auto [uniform_below, uniform_above] = steps_around(uniform_steps);
    for (const auto& [q, variant] : {std::pair{uniform_below, "uniform-below"}, std::pair{uniform_above, "uniform-above"}}) {
      std::vector<int> all(tex.tileCount(), -1);
      const std::size_t qi = std::size_t(std::find(tex.qualities.begin(), tex.qualities.end(), q) - tex.qualities.begin());
      for (std::size_t t = 0; t < all.size(); ++t)
        if (bundle.tables[0].used[t]) all[t] = int(qi);
      write_level_glb(d / (std::string(variant) + ".glb"), model, bundle, assemble(bundle, ref, shown, all));
      info[variant] = {{"quality", q}, {"bytes", std::find_if(uniform_steps.begin(), uniform_steps.end(), [&](const auto& s) { return s.second == q; })->first}};
    }
    const auto [whole_below, whole_above] = steps_around(whole_steps);
    for (const auto& [q, variant] : {std::pair{whole_below, "whole-below"}, std::pair{whole_above, "whole-above"}}) {
      JpegEncoder encoder;
      int w = 0, h = 0;
      const auto jpeg = encoder.encode({ref.data.data(), ref.width, ref.height, ref.width * ref.channels, ref.channels}, q);
      write_level_glb(d / (std::string(variant) + ".glb"), model, bundle, Pixels{ref.width, ref.height, ref.channels, decode_jpeg(jpeg, ref.channels, w, h)});
      info[variant] = {{"quality", q}, {"bytes", jpeg.size()}};
    }
    std::ofstream(d / "run.json") << info.dump(1) << "\n";
  }
}

std::vector<double> parse_list(const std::string& s) {
  std::vector<double> out;
  std::stringstream in(s);
  for (std::string item; std::getline(in, item, ',');) out.push_back(std::stod(item));
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> positional;
  double rate = 50000, limit = 20;
  int offsets = 3;
  unsigned seed = 11;
  std::vector<double> shares{kAnytimeBaseShare};
  std::string json_path, glb_dir, glbs_policy;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw std::runtime_error(a + " needs a value");
      return argv[++i];
    };
    if (a == "--rate") rate = std::stod(value());
    else if (a == "--limit") limit = std::stod(value());
    else if (a == "--offsets") offsets = std::stoi(value());
    else if (a == "--seed") seed = unsigned(std::stoul(value()));
    else if (a == "--base-shares") shares = parse_list(value());
    else if (a == "--json") json_path = value();
    else if (a == "--glbs") glb_dir = value();
    else if (a == "--glbs-policy") glbs_policy = value();
    else positional.push_back(a);
  }
  if (positional.size() < 3) {
    std::fprintf(stderr, "usage: bench_texture_quality BUNDLE.gltf TEXTURE TRACE... [--rate B/s] [--limit s] [--offsets N] [--base-shares a,b] [--json FILE]\n");
    return 2;
  }
  try {
    const std::filesystem::path bundle_path = positional[0];
    const StreamingBundle bundle = load_streaming_bundle(bundle_path);
    const tinygltf::Model model = load_gltf(bundle_path);
    const TiledTexture& tex = bundle.ext.textures[0];
    const TileTables& tables = bundle.tables[0];
    const std::size_t tiles = tex.tileCount(), qualities = tex.qualities.size();

    // The reference: the original texture as the converter tiled it (alpha dropped, grey kept grey).
    const Pixels ref = bench::reference_texture(positional[1]);
    if (std::uint32_t(ref.width) != tex.width || std::uint32_t(ref.height) != tex.height) throw std::runtime_error("the texture's size is not the bundle's");

    const LevelGeometry finest = read_level_geometry(model, bundle.ext, bundle.ext.levels.size() - 1);
    const std::vector<std::uint32_t> triangles = bench::all_triangles(finest);
    ErrorTables e;
    e.plainWeights = texel_weights(ref.width, ref.height, finest.texcoords, finest.positions, triangles, false);
    e.surfaceWeights = texel_weights(ref.width, ref.height, finest.texcoords, finest.positions, triangles, true);
    for (float w : e.plainWeights) e.plainTotal += w;
    for (float w : e.surfaceWeights) e.surfaceTotal += w;

    // Every tile at every quality, decoded from the bundle's own files.
    e.plain.assign(qualities * tiles, 0);
    e.surface.assign(qualities * tiles, 0);
    for (std::size_t k = 0; k < qualities; ++k) {
      for (std::uint32_t t = 0; t < tiles; ++t) {
        if (!tables.used[t]) continue;
        const TileRect r = tile_rect(tex, t);
        int w = 0, h = 0;
        const std::vector<std::uint8_t> px = bench::decode_stored_tile(bundle, k, t, ref.channels, w, h);
        e.plain[k * tiles + t] = weighted_squared_error(px.data(), ref, e.plainWeights, int(r.x0), int(r.y0), w, h);
        e.surface[k * tiles + t] = weighted_squared_error(px.data(), ref, e.surfaceWeights, int(r.x0), int(r.y0), w, h);
      }
    }
    // The fallback, scaled up as the client shows it; every tile starts there.
    const std::vector<std::uint8_t> shown = bench::fallback_shown(bundle, model, ref);
    e.plainFallback.assign(tiles, 0);
    e.surfaceFallback.assign(tiles, 0);
    for (std::uint32_t t = 0; t < tiles; ++t) {
      const TileRect r = tile_rect(tex, t);
      const std::uint8_t* at = &shown[(std::size_t(r.y0) * tex.width + r.x0) * std::size_t(ref.channels)];
      e.plainFallback[t] = weighted_squared_error(at, ref, e.plainWeights, int(r.x0), int(r.y0), int(r.width), int(r.height), ref.width);
      e.surfaceFallback[t] = weighted_squared_error(at, ref, e.surfaceWeights, int(r.x0), int(r.y0), int(r.width), int(r.height), ref.width);
    }
    double fallback_plain = 0, fallback_surface = 0;
    for (std::size_t t = 0; t < tiles; ++t) fallback_plain += e.plainFallback[t], fallback_surface += e.surfaceFallback[t];

    // Uniform quality, and one whole-image JPEG, at every ladder step.
    std::vector<Point> uniform{{0, psnr(fallback_plain, e.plainTotal), psnr(fallback_surface, e.surfaceTotal)}};
    std::vector<std::pair<double, int>> uniform_steps, whole_steps;  // (bytes, quality) of each ladder step
    std::vector<Point> whole = uniform;
    JpegEncoder encoder;
    for (std::size_t k = 0; k < qualities; ++k) {
      double bytes = 0, plain = 0, surface = 0;
      for (std::size_t t = 0; t < tiles; ++t) {
        if (tables.used[t]) bytes += tables.size(k, t, tiles), plain += e.plain[k * tiles + t], surface += e.surface[k * tiles + t];
        else plain += e.plainFallback[t], surface += e.surfaceFallback[t];
      }
      uniform.push_back({bytes, psnr(plain, e.plainTotal), psnr(surface, e.surfaceTotal)});
      uniform_steps.push_back({bytes, tex.qualities[k]});
      const std::vector<std::uint8_t> jpeg = encoder.encode({ref.data.data(), ref.width, ref.height, ref.width * ref.channels, ref.channels}, tex.qualities[k]);
      int w = 0, h = 0;
      const std::vector<std::uint8_t> px = decode_jpeg(jpeg, ref.channels, w, h);
      whole_steps.push_back({double(jpeg.size()), tex.qualities[k]});
      whole.push_back({double(jpeg.size()), psnr(weighted_squared_error(px.data(), ref, e.plainWeights, 0, 0, w, h), e.plainTotal),
                       psnr(weighted_squared_error(px.data(), ref, e.surfaceWeights, 0, 0, w, h), e.surfaceTotal)});
    }
    std::sort(whole.begin(), whole.end(), [](const Point& a, const Point& b) { return a.bytes < b.bytes; });

    // The progressive stream, when the bundle has one: every tile after every scan count a step leaves it
    // at, decoded from the stream file.
    std::map<std::pair<std::uint32_t, std::uint32_t>, std::pair<double, double>> stream_error;  // (tile, scans) -> (plain, surface)
    StreamTiles stream;
    if (tex.progressive && tables.progressive) {
      const ProgressiveTiles& pg = *tex.progressive;
      const ProgressiveTables& pt = *tables.progressive;
      stream.file = bench::read_file(bundle.folder / pg.uri);
      stream.record = &pg;
      stream.tables = &pt;
      stream.scans.resize(tiles);
      if (stream.file.size() != pg.byteLength) throw std::runtime_error(pg.uri + ": not the size the bundle declares");
      const std::size_t step_count = pt.steps.size() / 2;
      std::uint64_t at = pg.headerLength;
      for (std::size_t i = 0; i < step_count; ++i) {
        const std::uint32_t t = pt.steps[2 * i], n = pt.steps[2 * i + 1];
        for (std::size_t k = stream.scans[t].size(); k < n; ++k) {
          stream.scans[t].push_back(std::span<const std::uint8_t>(stream.file).subspan(std::size_t(at), pt.scanSizes[t * pg.scans + k]));
          at += pt.scanSizes[t * pg.scans + k];
        }
        const TileRect r = tile_rect(tex, t);
        int w = 0, h = 0;
        const std::vector<std::uint8_t> px = stream.decode(t, n, ref.channels, w, h);
        stream_error[{t, n}] = {weighted_squared_error(px.data(), ref, e.plainWeights, int(r.x0), int(r.y0), w, h),
                                weighted_squared_error(px.data(), ref, e.surfaceWeights, int(r.x0), int(r.y0), w, h)};
      }
    }

    struct Config {
      std::string name;
      SchedulePolicy policy;
      double baseShare;
    };
    std::vector<Config> configs;
    for (double share : shares) configs.push_back({"rd(base " + std::to_string(int(std::lround(share * 100))) + "%)", SchedulePolicy::RateDistortion, share});
    configs.push_back({"deadline(eq.5)", SchedulePolicy::Deadline, 0});
    if (!stream_error.empty()) configs.push_back({"progressive", SchedulePolicy::Progressive, 0});
    if (glbs_policy.empty()) glbs_policy = configs.front().name;
    if (std::none_of(configs.begin(), configs.end(), [&](const Config& c) { return c.name == glbs_policy; }))
      throw std::runtime_error("--glbs-policy: no policy '" + glbs_policy + "' in this run (a stream-less bundle has no 'progressive')");
    const std::vector<double> cuts{0.25, 0.5, 0.75, 1.0};

    nlohmann::json report;
    report["bundle"] = bundle_path.string();
    report["rateBytesPerSecond"] = rate;
    report["limitSeconds"] = limit;
    std::map<std::pair<std::string, double>, std::vector<double>> gain_plain, gain_surface, gain_whole;
    // Per run, the state at the limit of the first policy and of eq. 5, for the GLBs.
    std::vector<FinalState> finals;
    std::mt19937 rng(seed);
    const double history = 30;
    std::printf("%-34s %7s %-16s %5s %9s %8s %8s %8s %8s %8s\n", "trace", "offset", "policy", "cut", "KB", "dB", "uniform", "gain", "surf.gain", "whole");
    for (std::size_t p = 2; p < positional.size(); ++p) {
      const BandwidthTrace raw = BandwidthTrace::load(positional[p]);
      const BandwidthTrace trace = raw.scaled(rate / raw.mean_rate(0, raw.duration()));
      std::uniform_real_distribution<double> start(history, history + trace.duration());
      for (int k = 0; k < offsets; ++k) {
        const double offset = start(rng);
        const double beta0 = trace.mean_rate(offset - history, offset);
        FinalState final_state;
        for (const Config& c : configs) {
          auto transport = make_trace_transport(bundle.folder, trace, offset, 0);
          TextureTransferOptions o;
          o.policy = c.policy;
          o.baseShare = c.baseShare;
          o.T0 = limit;
          o.beta0 = beta0;
          o.hardDeadline = transport->now() + limit;
          SilentProgress quiet;
          const TextureTransfer tt = transfer_texture(*transport, bundle.ext, bundle.tables, bundle.ext.levels.size() - 1, o, nullptr, quiet);
          if (std::getenv("TEXMESH_BENCH_EVENTS"))
            for (const TileEvent& ev : tt.outcome.events)
              std::fprintf(stderr, "%s %.1f %s: tile %u q%d %llu B at %.2f s, %.2f s%s%s\n", trace.name().c_str(), offset, c.name.c_str(), ev.tile, ev.quality,
                           (unsigned long long)ev.bytes, ev.start, ev.act, ev.upgrade ? " upgrade" : "", ev.fault.c_str());
          for (double cut : cuts) {
            const double at = cut * limit;
            std::vector<int> have(tiles, -1);
            std::vector<std::uint32_t> scans(tiles, 0);  // the stream's steps: a step is shown when its run has come
            double bytes = 0;
            for (const TileEvent& ev : tt.outcome.events) {
              bytes += double(ev.bytes) * std::clamp((at - ev.start) / std::max(ev.act, 1e-9), 0.0, 1.0);
              if (!ev.fault.empty()) continue;
              if (ev.scans && ev.start + ev.act <= at + 1e-9) {
                scans[ev.tile] = std::max(scans[ev.tile], ev.scans);
              } else if (!ev.scans && ev.start + ev.act <= at + 1e-9) {
                const std::size_t q = std::size_t(std::find(tex.qualities.begin(), tex.qualities.end(), ev.quality) - tex.qualities.begin());
                have[ev.tile] = std::max(have[ev.tile], int(q));
              }
            }
            double plain = 0, surface = 0;
            for (std::uint32_t t = 0; t < tiles; ++t) {
              if (scans[t]) {
                const auto& [sp, ss] = stream_error.at({t, scans[t]});
                plain += sp, surface += ss;
                continue;
              }
              plain += have[t] < 0 ? e.plainFallback[t] : e.plain[std::size_t(have[t]) * tiles + t];
              surface += have[t] < 0 ? e.surfaceFallback[t] : e.surface[std::size_t(have[t]) * tiles + t];
            }
            const Point got{bytes, psnr(plain, e.plainTotal), psnr(surface, e.surfaceTotal)};
            const Point uni = at_bytes(uniform, bytes), jpg = at_bytes(whole, bytes);
            if (cut == 1.0 && c.name == glbs_policy) {
              final_state.trace = trace.name(), final_state.offset = offset, final_state.gain = got.plain - uni.plain, final_state.bytes = bytes;
              final_state.ours = have, final_state.oursScans = scans;
            }
            if (cut == 1.0 && c.policy == SchedulePolicy::Deadline) final_state.paper = have;
            gain_plain[{c.name, cut}].push_back(got.plain - uni.plain);
            gain_surface[{c.name, cut}].push_back(got.surface - uni.surface);
            gain_whole[{c.name, cut}].push_back(got.plain - jpg.plain);
            std::printf("%-34s %7.1f %-16s %4.0f%% %9.1f %8.2f %8.2f %+8.2f %+8.2f %8.2f\n", trace.name().c_str(), offset, c.name.c_str(), cut * 100, bytes / 1000,
                        got.plain, uni.plain, got.plain - uni.plain, got.surface - uni.surface, jpg.plain);
            report["runs"].push_back({{"trace", trace.name()}, {"offsetS", offset}, {"policy", c.name}, {"cut", cut}, {"bytes", bytes},
                                      {"psnr", got.plain}, {"psnrSurface", got.surface}, {"uniformPsnr", uni.plain}, {"uniformPsnrSurface", uni.surface},
                                      {"wholeJpegPsnr", jpg.plain}});
          }
        }
        finals.push_back(final_state);
      }
    }
    if (!glb_dir.empty() && !finals.empty()) write_glbs(glb_dir, finals, model, bundle, ref, shown, uniform_steps, whole_steps, stream.record ? &stream : nullptr);
    std::printf("\nGain in dB over uniform quality at equal bytes (plain covered texels; surface-weighted), and over one whole-image JPEG\n");
    std::printf("%-16s %5s %5s %22s %22s %22s\n", "policy", "cut", "runs", "plain min/median", "surface min/median", "vs whole min/median");
    for (const auto& [key, v] : gain_plain) {
      auto stats = [](std::vector<double> x) {
        std::sort(x.begin(), x.end());
        return std::pair{x.front(), x[x.size() / 2]};
      };
      const auto a = stats(v), b = stats(gain_surface[key]), w = stats(gain_whole[key]);
      std::printf("%-16s %4.0f%% %5zu %10.2f / %9.2f %10.2f / %9.2f %10.2f / %9.2f\n", key.first.c_str(), key.second * 100, v.size(), a.first, a.second, b.first,
                  b.second, w.first, w.second);
      report["summary"].push_back({{"policy", key.first}, {"cut", key.second}, {"runs", v.size()}, {"minGainDb", a.first}, {"medianGainDb", a.second},
                                   {"minSurfaceGainDb", b.first}, {"medianSurfaceGainDb", b.second}, {"minGainOverWholeJpegDb", w.first},
                                   {"medianGainOverWholeJpegDb", w.second}});
    }
    if (!json_path.empty()) std::ofstream(json_path) << report.dump(1) << "\n";
  } catch (const std::exception& ex) {
    std::fprintf(stderr, "bench_texture_quality: %s\n", ex.what());
    return 1;
  }
  return 0;
}
