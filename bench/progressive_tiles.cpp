// Progressive JPEG tiles against the baseline ladder (issue 11, point 3): does appending scans beat
// fetching a tile again at a higher quality?
// Every used tile is encoded as a progressive JPEG (the converter's scan script, libjpeg's simple
// progression beside it, or a bit-plane one) at each top quality given, three ways: each tile on its own
// with its own per-scan Huffman tables (counted in its bytes); cut from a strip of tiles that shares them
// (progressive_strip.h; the tables counted once);
// the same in 4:4:4; and, for a JPEG source, with the source's own quantisation tables. Each scan prefix,
// ended with EOI, is decoded and its error measured against the original texture over the texels the UVs
// reach. Two views:
//  - fetched once: the texture's equal-slope choice over the prefixes beside the one over the baseline
//    ladder (the bundle's stored tile sizes, shared tables not counted) and uniform quality;
//  - anytime: every tile's prefixes as one stream, the next scans of whichever tile gains the most per
//    byte first, from the fallback; cut anywhere, against uniform quality at those bytes. This is what a
//    client fetching scans would hold at every moment, whatever the link does.
// With --mip M every error is measured at mip level M instead: the mean of each 2^M x 2^M block of texels
// (weighted by the blocks' weights), what a view that shows the texture M mip levels down sees. The
// shared-table streams keep the converter's order (by the distortion tables' E, across mip levels 0-2)
// as a client receives them, measured this way; tiles on their own are ordered by the error measured.
// Usage: bench_progressive_tiles BUNDLE.gltf TEXTURE [--top 90,95,100] [--planes N: a bit-plane script] [--mip M]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include "bundle_texture.h"
#include "jpeg_ladder.h"
#include "progressive_stream.h"
#include "texmesh/gltf_file.h"
#include "texmesh/image_io.h"
#include "texmesh/jpeg_codec.h"
#include "texmesh/level_reader.h"
#include "texmesh/rate_distortion.h"
#include "texmesh/streaming_bundle_file.h"
#include "texmesh/tile_addressing.h"
#include "tile_grid.h"

namespace {

using namespace texmesh;

// Every prefix of a tile's scans: bytes (those after what the texture shares) and squared error.
struct Prefixes {
  std::size_t scans = 0;
  double shared = 0;                              // bytes sent once for the texture
  std::vector<std::vector<std::uint32_t>> bytes;  // [tile][prefix]
  std::vector<std::vector<double>> errors;
  std::vector<StreamStep> steps;  // the stream's order over them
  double seconds = 0;             // to build the converter's stream (wall, both cores)
};

// The weighted squared error of a w x h rectangle at (x0, y0) at mip level `mip`: per 2^mip block wholly
// inside it, the blocks' summed weight times the mean over channels of its squared mean difference.
double mip_squared_error(const std::uint8_t* decoded, int pitch, const Pixels& ref, const std::vector<float>& weights, int x0, int y0, int w, int h, int mip) {
  if (mip == 0) return weighted_squared_error(decoded, ref, weights, x0, y0, w, h, pitch);
  const int b = 1 << mip;
  const std::size_t c = std::size_t(ref.channels), stride = std::size_t(pitch > 0 ? pitch : w) * c;
  double total = 0;
  for (int by = 0; by + b <= h; by += b)
    for (int bx = 0; bx + b <= w; bx += b) {
      double weight = 0;
      std::vector<double> diff(c, 0.0);
      for (int y = by; y < by + b; ++y) {
        const std::size_t row = std::size_t(y0 + y) * std::size_t(ref.width) + std::size_t(x0 + bx);
        for (int x = 0; x < b; ++x) {
          weight += weights[row + std::size_t(x)];
          for (std::size_t k = 0; k < c; ++k)
            diff[k] += double(decoded[std::size_t(y) * stride + (std::size_t(bx + x)) * c + k]) - double(ref.data[(row + std::size_t(x)) * c + k]);
        }
      }
      double e = 0;
      for (double d : diff) e += (d / (b * b)) * (d / (b * b));
      total += weight * e / double(c);
    }
  return total;
}

struct Measure {
  const Pixels& ref;
  const std::vector<float>& weights;
  int mip = 0;
  double of(const std::uint8_t* px, int pitch, const TileRect& r) const {
    return mip_squared_error(px, pitch, ref, weights, int(r.x0), int(r.y0), int(r.width), int(r.height), mip);
  }
  double error(const std::vector<std::uint8_t>& jpeg, const TileRect& r) const {
    int w = 0, h = 0;
    const auto px = decode_jpeg(jpeg, ref.channels, w, h);
    if (w != int(r.width) || h != int(r.height)) throw std::runtime_error("a prefix decoded to the wrong size");
    return of(px.data(), 0, r);
  }
  const std::uint8_t* origin(const TileRect& r) const { return ref.data.data() + (std::size_t(r.y0) * std::size_t(ref.width) + r.x0) * std::size_t(ref.channels); }
};

// Each tile a progressive JPEG of its own (a strip of one tile): its Huffman tables, in the markers before
// each scan, are counted in its bytes; the frame before them is not.
Prefixes own_tables(const TiledTexture& tex, const std::vector<std::uint8_t>& used, const Measure& m, const StripCoding& coding) {
  Prefixes p;
  p.bytes.resize(tex.tileCount());
  p.errors.resize(tex.tileCount());
  for (std::uint32_t t = 0; t < tex.tileCount(); ++t) {
    if (!used[t]) continue;
    const TileRect r = tile_rect(tex, t);
    const ProgressiveStrip alone = encode_progressive_strip({m.origin(r)}, int(r.width), int(r.height), m.ref.width * m.ref.channels, m.ref.channels, coding);
    p.scans = alone.scanMarkers.size();
    std::uint32_t bytes = 0;
    for (std::size_t k = 0; k < p.scans; ++k) {
      bytes += std::uint32_t(alone.scanMarkers[k].size() + alone.data[0][k].size());
      p.bytes[t].push_back(bytes);
      p.errors[t].push_back(m.error(progressive_prefix(alone, 0, k + 1), r));
    }
  }
  return p;
}

// The converter's stream (progressive_stream.h): strips of equal-sized tiles sharing their tables.
// `fallback`: the tiles' fallback distortions as the converter measures them (its E), for its order.
Prefixes shared_tables(const TiledTexture& tex, const std::vector<std::uint8_t>& used, const Measure& m, const std::vector<double>& fallback,
                       const StripCoding& coding) {
  StreamJob job;
  job.pixels = &m.ref;
  job.grid = {int(tex.width), int(tex.height), int(tex.tileWidth), int(tex.tileHeight), int(tex.columns), int(tex.rows)};
  job.used = used;
  job.weights = &m.weights;
  job.fallbackDistortions = fallback;
  job.coding = coding;
  const auto start = std::chrono::steady_clock::now();
  const ProgressiveStream stream = build_progressive_stream(job);
  Prefixes p;
  p.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  for (const ProgressiveStrip& strip : stream.strips) p.shared += double(strip.sharedBytes()), p.scans = strip.scanMarkers.size();
  p.bytes = stream.prefixBytes;
  p.errors = stream.prefixErrors;
  p.steps = stream.steps;
  // The converter's order (by the distortion tables' E), measured as this benchmark measures.
  for (std::uint32_t t = 0; t < p.errors.size(); ++t)
    for (std::size_t k = 0; k < p.errors[t].size(); ++k) p.errors[t][k] = m.error(stream.tile_prefix(t, std::uint32_t(k + 1)), tile_rect(tex, t));
  for (StreamStep& s : p.steps) s.distortion = p.errors[s.tile][s.scans - 1];
  return p;
}

struct Curve {
  std::vector<double> bytes, se;  // rising bytes, falling squared error
};

// The equal-slope totals of a [choice][tiles] table over a dense lambda sweep (fallback excluded: every
// tile gets some choice), like the converter's grid.
Curve equal_slope_curve(const std::vector<float>& d, const std::vector<std::uint32_t>& s, std::size_t choices, std::size_t tiles,
                        const std::vector<std::uint8_t>& used) {
  std::vector<float> never(tiles, 1e30f);
  const TileRateDistortion table{d.data(), s.data(), never.data(), choices, tiles};
  Curve c;
  for (int k = 0; k <= 400; ++k) {
    const double lambda = std::pow(10.0, -3 + 7.0 * k / 400);
    double bytes = 0, se = 0;
    for (std::size_t t = 0; t < tiles; ++t) {
      if (!used[t]) continue;
      const std::size_t q = equal_slope_index(table, t, lambda);
      bytes += s[q * tiles + t];
      se += d[q * tiles + t];
    }
    c.bytes.push_back(bytes);
    c.se.push_back(se);
  }
  return c;
}

Curve equal_slope_curve(const Prefixes& p, const std::vector<std::uint8_t>& used) {
  const std::size_t tiles = p.bytes.size();
  std::vector<std::uint32_t> s(p.scans * tiles, 0);
  std::vector<float> d(p.scans * tiles, 0);
  for (std::size_t t = 0; t < tiles; ++t)
    for (std::size_t k = 0; k < p.bytes[t].size(); ++k) s[k * tiles + t] = p.bytes[t][k], d[k * tiles + t] = float(p.errors[t][k]);
  return equal_slope_curve(d, s, p.scans, tiles, used);
}

// Least squared error a curve reaches within `budget` bytes (infinity when none fits).
double best_within(const Curve& c, double budget) {
  double best = INFINITY;
  for (std::size_t k = 0; k < c.bytes.size(); ++k)
    if (c.bytes[k] <= budget) best = std::min(best, c.se[k]);
  return best;
}

// A stream's decoded error after each of its steps, from every tile at its fallback.
Curve anytime_curve(const Prefixes& p, const std::vector<double>& fallback) {
  std::vector<double> now = fallback;
  Curve c{{0.0}, {0.0}};
  for (double f : fallback) c.se[0] += f;
  for (const StreamStep& s : p.steps) {
    c.bytes.push_back(c.bytes.back() + s.bytes);
    c.se.push_back(c.se.back() - (now[s.tile] - s.distortion));
    now[s.tile] = s.distortion;
  }
  return c;
}

// The error of an anytime curve after `budget` bytes: its last whole step within them.
double anytime_at(const Curve& c, double budget) {
  const auto it = std::upper_bound(c.bytes.begin(), c.bytes.end(), budget);
  return c.se[std::size_t(it - c.bytes.begin()) - 1];
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<int> tops{90, 95, 100};
  int planes = 0, mip = 0;
  std::vector<std::string> positional;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--top" && i + 1 < argc) {
      tops.clear();
      std::stringstream in(argv[++i]);
      for (std::string q; std::getline(in, q, ',');) tops.push_back(std::stoi(q));
    } else if (a == "--planes" && i + 1 < argc) {
      planes = std::stoi(argv[++i]);
    } else if (a == "--mip" && i + 1 < argc) {
      mip = std::stoi(argv[++i]);
    } else {
      positional.push_back(a);
    }
  }
  if (positional.size() != 2) {
    std::fprintf(stderr, "usage: bench_progressive_tiles BUNDLE.gltf TEXTURE [--top 90,95,100] [--planes N] [--mip M]\n");
    return 2;
  }
  try {
    const StreamingBundle bundle = load_streaming_bundle(positional[0]);
    const tinygltf::Model model = load_gltf(positional[0]);
    const TiledTexture& tex = bundle.ext.textures[0];
    const TileTables& tables = bundle.tables[0];
    const std::size_t tiles = tex.tileCount(), qualities = tex.qualities.size();
    const Pixels ref = bench::reference_texture(positional[1]);
    const LevelGeometry finest = read_level_geometry(model, bundle.ext, bundle.ext.levels.size() - 1);
    const std::vector<std::uint32_t> triangles = bench::all_triangles(finest);
    const std::vector<float> weights = texel_weights(ref.width, ref.height, finest.texcoords, finest.positions, triangles, false);
    if (mip < 0 || mip > 4) throw std::runtime_error("--mip: 0 to 4");
    const Measure measure{ref, weights, mip};
    double covered = 0;
    for (float w : weights) covered += w;
    auto psnr = [&](double se) { return 10 * std::log10(255.0 * 255.0 * covered / se); };

    // The baseline ladder as stored, and the fallback every tile shows before it arrives.
    std::vector<float> base_d(qualities * tiles, 0);
    for (std::size_t k = 0; k < qualities; ++k) {
      for (std::uint32_t t = 0; t < tiles; ++t) {
        if (!tables.used[t]) continue;
        int w = 0, h = 0;
        const auto px = bench::decode_stored_tile(bundle, k, t, ref.channels, w, h);
        const TileRect r = tile_rect(tex, t);
        base_d[k * tiles + t] = float(measure.of(px.data(), 0, r));
      }
    }
    const std::vector<std::uint8_t> shown = bench::fallback_shown(bundle, model, ref);
    std::vector<double> fallback(tiles, 0), fallback_tables(tiles, 0);  // as measured here; as the converter measures (its order's)
    for (std::uint32_t t = 0; t < tiles; ++t) {
      const TileRect r = tile_rect(tex, t);
      const std::uint8_t* at = &shown[(std::size_t(r.y0) * tex.width + r.x0) * std::size_t(ref.channels)];
      fallback[t] = measure.of(at, ref.width, r);
      fallback_tables[t] = multiscale_squared_error(at, ref, weights, int(r.x0), int(r.y0), int(r.width), int(r.height), ref.width);
    }
    // Uniform quality: every used tile at one ladder step, linear in PSNR between steps (the fallback at 0).
    std::vector<std::pair<double, double>> uniform{{0.0, 0.0}};  // (bytes, PSNR)
    for (double f : fallback) uniform[0].second += f;
    uniform[0].second = psnr(uniform[0].second);
    Curve uniform_steps;
    for (std::size_t k = 0; k < qualities; ++k) {
      double bytes = 0, se = 0;
      for (std::size_t t = 0; t < tiles; ++t) {
        if (tables.used[t]) bytes += tables.size(k, t, tiles), se += base_d[k * tiles + t];
        else se += fallback[t];
      }
      uniform.push_back({bytes, psnr(se)});
      uniform_steps.bytes.push_back(bytes);
      uniform_steps.se.push_back(se);
    }
    auto uniform_at = [&](double bytes) {
      for (std::size_t k = 1; k < uniform.size(); ++k)
        if (bytes <= uniform[k].first)
          return uniform[k - 1].second + (bytes - uniform[k - 1].first) / (uniform[k].first - uniform[k - 1].first) * (uniform[k].second - uniform[k - 1].second);
      return uniform.back().second;
    };
    const std::vector<double> budgets_kb{100, 200, 350, 500, 750, 1000, 1500};
    std::vector<std::pair<std::string, Prefixes>> variants;
    // The converter's script (empty: its default), libjpeg's beside it, or the bit planes asked for.
    const auto script = planes > 0 ? bit_plane_script(ref.channels, planes - 1) : std::vector<jpeg_scan_info>{};
    const std::string script_name = planes > 0 ? std::to_string(planes) + " planes" : "low-first";
    const std::vector<jpeg_scan_info> libjpegs = libjpeg_simple_script(ref.channels);
    for (int top : tops) {
      const std::string name = "q" + std::to_string(top) + " " + script_name;
      variants.emplace_back(name + ", own tables", own_tables(tex, tables.used, measure, {top, {}, script, false}));
      Prefixes& own = variants.back().second;
      own.steps = stream_order(own.bytes, own.errors, fallback, tables.used);
      variants.emplace_back(name + ", shared", shared_tables(tex, tables.used, measure, fallback_tables, {top, {}, script, false}));
      variants.emplace_back(name + ", shared 4:4:4", shared_tables(tex, tables.used, measure, fallback_tables, {top, {}, script, true}));
      variants.emplace_back("q" + std::to_string(top) + " libjpeg's, shared", shared_tables(tex, tables.used, measure, fallback_tables, {top, {}, libjpegs, false}));
    }
    // A JPEG source's own quantisation: its top scan re-quantises nothing.
    const std::vector<std::uint8_t> source = bench::read_file(positional[1]);
    if (source.size() > 2 && source[0] == 0xFF && source[1] == 0xD8) {
      const std::vector<QuantTable> own_quantisation = jpeg_quant_tables(source);
      variants.emplace_back("source tables " + script_name + ", shared", shared_tables(tex, tables.used, measure, fallback_tables, {100, own_quantisation, script, false}));
      variants.emplace_back("source tables libjpeg's, shared", shared_tables(tex, tables.used, measure, fallback_tables, {100, own_quantisation, libjpegs, false}));
    }
    std::printf("texture %ux%u, %zu tiles; PSNR over the %.0f covered texels", tex.width, tex.height, tiles, covered);
    if (mip > 0) std::printf(", at mip level %d (%dx%d blocks)", mip, 1 << mip, 1 << mip);
    std::printf("\n\n");
    std::printf("Fetched once, each tile at its equal-slope choice (no fallback):\n%-34s", "KB");
    for (double kb : budgets_kb) std::printf(" %6.0f", kb);
    std::printf("\n");
    auto row = [&](const std::string& name, auto&& se_at) {
      std::printf("%-34s", name.c_str());
      for (double kb : budgets_kb) {
        const double se = se_at(kb * 1000);
        if (std::isfinite(se)) std::printf(" %6.2f", psnr(se));
        else std::printf(" %6s", "-");
      }
      std::printf("\n");
    };
    const Curve ladder = equal_slope_curve(base_d, tables.sizes, qualities, tiles, tables.used);
    row("baseline ladder", [&](double b) { return best_within(ladder, b); });
    row("uniform quality", [&](double b) { return best_within(uniform_steps, b); });
    for (const auto& [name, p] : variants) {
      const Curve c = equal_slope_curve(p, tables.used);
      row("progressive " + name, [&](double b) { return best_within(c, b); });
    }

    std::printf("\nAnytime: one stream of scans in gain-per-byte order from the fallback, cut at each budget, against uniform\n"
                "quality at those bytes (linear between steps); shared bytes sent once, not counted (like the ladder's tables); uniform\n"
                "q100 is %.0f KB\n", uniform.back().first / 1000);
    const double top_bytes = uniform.back().first;
    const std::vector<double> fractions{0.05, 0.1, 0.25, 0.5, 0.75, 1.0};
    std::printf("%-34s", "gain in dB at % of q100's bytes");
    for (double f : fractions) std::printf(" %6.0f", f * 100);
    std::printf("   least over 1%%..100%% (at KB)   shared KB   built in s\n");
    for (const auto& [name, p] : variants) {
      const Curve c = anytime_curve(p, fallback);
      std::printf("%-34s", name.c_str());
      for (double f : fractions) std::printf(" %+6.2f", psnr(anytime_at(c, f * top_bytes)) - uniform_at(f * top_bytes));
      double worst = INFINITY, worst_at = 0;
      for (int k = 0; k <= 300; ++k) {
        const double b = top_bytes * (0.01 + 0.99 * k / 300);
        const double gain = psnr(anytime_at(c, b)) - uniform_at(b);
        if (gain < worst) worst = gain, worst_at = b;
      }
      std::printf("   %+6.2f (%.0f)   %.1f", worst, worst_at / 1000, p.shared / 1000);
      if (p.seconds > 0) std::printf("   %.2f", p.seconds);
      std::printf("\n");
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_progressive_tiles: %s\n", e.what());
    return 1;
  }
  return 0;
}
