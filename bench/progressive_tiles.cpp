// Progressive JPEG tiles against the baseline ladder (issue 11, point 3): does appending scans beat
// fetching a tile again at a higher quality?
// Every used tile of a bundle is encoded once as a progressive JPEG (libjpeg's scan script, optimised
// Huffman tables) at each of a few top qualities; each scan prefix, ended with EOI, is decoded and its
// error measured against the original texture over the texels the UVs reach. Per tile, the prefixes
// are a ladder whose upgrades cost only the appended bytes. The texture's equal-slope hull over the
// prefixes is set beside the hull over the baseline ladder (the bundle's stored tile sizes, shared tables
// not counted), at the same byte budgets. Bytes of a prefix: everything after the shareable header
// (SOI, APP0 and DQT; the progressive stream's Huffman tables are per scan and counted).
// Usage: bench_progressive_tiles BUNDLE.gltf TEXTURE [--top 90,95,100] [--planes N: a bit-plane script]
#include <cstdio>
// jpeglib.h needs FILE and size_t first.
#include <jpeglib.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "bundle_texture.h"
#include "jpeg_ladder.h"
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

// A scan script of successive approximation alone: DC in full, then every component's AC coefficients a bit
// plane at a time from bit `top` down, luma first at each plane (the chroma planes a step behind).
std::vector<jpeg_scan_info> bit_plane_script(int channels, int top) {
  std::vector<jpeg_scan_info> s;
  jpeg_scan_info dc{};
  dc.comps_in_scan = channels;
  for (int c = 0; c < channels; ++c) dc.component_index[c] = c;
  s.push_back(dc);  // Ss = Se = Ah = Al = 0
  auto ac = [&](int comp, int ah, int al) {
    jpeg_scan_info i{};
    i.comps_in_scan = 1;
    i.component_index[0] = comp;
    i.Ss = 1;
    i.Se = 63;
    i.Ah = ah;
    i.Al = al;
    s.push_back(i);
  };
  const int chroma_top = std::max(0, top - 1);
  for (int al = top; al >= 0; --al) {
    ac(0, al == top ? 0 : al + 1, al);
    if (channels == 3 && al <= chroma_top)
      for (int comp : {1, 2}) ac(comp, al == chroma_top ? 0 : al + 1, al);
  }
  return s;
}

// A progressive JPEG of a w x h block (pitch in bytes) at `quality`: libjpeg's standard scan script, or
// the bit-plane one from bit `planes - 1`.
std::vector<std::uint8_t> encode_progressive(const std::uint8_t* pixels, int w, int h, int pitch, int channels, int quality, int planes) {
  jpeg_compress_struct c{};
  jpeg_error_mgr err{};
  c.err = jpeg_std_error(&err);
  jpeg_create_compress(&c);
  unsigned char* out = nullptr;
  unsigned long size = 0;
  jpeg_mem_dest(&c, &out, &size);
  c.image_width = JDIMENSION(w);
  c.image_height = JDIMENSION(h);
  c.input_components = channels;
  c.in_color_space = channels == 1 ? JCS_GRAYSCALE : JCS_RGB;
  jpeg_set_defaults(&c);
  jpeg_set_quality(&c, quality, TRUE);
  std::vector<jpeg_scan_info> script;
  if (planes > 0) {
    script = bit_plane_script(channels, planes - 1);
    c.scan_info = script.data();
    c.num_scans = int(script.size());
  } else {
    jpeg_simple_progression(&c);
  }
  jpeg_start_compress(&c, TRUE);
  while (c.next_scanline < c.image_height) {
    JSAMPROW row = const_cast<JSAMPROW>(pixels + std::size_t(c.next_scanline) * std::size_t(pitch));
    jpeg_write_scanlines(&c, &row, 1);
  }
  jpeg_finish_compress(&c);
  std::vector<std::uint8_t> bytes(out, out + size);
  jpeg_destroy_compress(&c);
  std::free(out);
  return bytes;
}

// Offsets where each scan's data ends (the next marker after its entropy-coded segment), and where the
// shareable header ends (the first marker that is not APP0 or DQT).
struct ScanLayout {
  std::size_t header = 0;
  std::vector<std::size_t> ends;
  std::vector<std::size_t> huffman;  // bytes of DHT segments before each end
};

ScanLayout scan_layout(const std::vector<std::uint8_t>& j) {
  ScanLayout s;
  std::size_t i = 2;  // after SOI
  std::size_t dht = 0;
  while (i + 4 <= j.size()) {
    if (j[i] != 0xFF) throw std::runtime_error("marker expected");
    const std::uint8_t m = j[i + 1];
    if (m == 0xD9) break;
    if (!s.header && m != 0xE0 && m != 0xDB) s.header = i;
    const std::size_t len = std::size_t(j[i + 2]) << 8 | j[i + 3];
    if (m == 0xC4) dht += 2 + len;
    i += 2 + len;
    if (m == 0xDA) {  // entropy-coded data up to the next real marker
      while (i + 1 < j.size() && !(j[i] == 0xFF && j[i + 1] != 0x00 && (j[i + 1] < 0xD0 || j[i + 1] > 0xD7))) ++i;
      s.ends.push_back(i);
      s.huffman.push_back(dht);
    }
  }
  return s;
}

struct Hull {
  std::vector<double> bytes, se;  // per lambda row
};

// The equal-slope totals of a [choice][tiles] table over a dense lambda sweep (fallback excluded: every
// tile gets some choice), like the converter's grid.
Hull equal_slope_curve(const std::vector<float>& d, const std::vector<std::uint32_t>& s, std::size_t choices, std::size_t tiles, const std::vector<std::uint8_t>& used) {
  std::vector<float> never(tiles, 1e30f);
  const TileRateDistortion table{d.data(), s.data(), never.data(), choices, tiles};
  Hull h;
  for (int k = 0; k <= 400; ++k) {
    const double lambda = std::pow(10.0, -3 + 7.0 * k / 400);
    double bytes = 0, se = 0;
    for (std::size_t t = 0; t < tiles; ++t) {
      if (!used[t]) continue;
      const std::size_t q = equal_slope_index(table, t, lambda);
      bytes += s[q * tiles + t];
      se += d[q * tiles + t];
    }
    h.bytes.push_back(bytes);
    h.se.push_back(se);
  }
  return h;
}

// Least squared error a curve reaches within `budget` bytes (infinity when none fits).
double best_within(const Hull& h, double budget) {
  double best = INFINITY;
  for (std::size_t k = 0; k < h.bytes.size(); ++k)
    if (h.bytes[k] <= budget) best = std::min(best, h.se[k]);
  return best;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<int> tops{90, 95, 100};
  int planes = 0;
  std::vector<std::string> positional;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--top" && i + 1 < argc) {
      tops.clear();
      std::stringstream in(argv[++i]);
      for (std::string q; std::getline(in, q, ',');) tops.push_back(std::stoi(q));
    } else if (a == "--planes" && i + 1 < argc) {
      planes = std::stoi(argv[++i]);
    } else {
      positional.push_back(a);
    }
  }
  if (positional.size() != 2) {
    std::fprintf(stderr, "usage: bench_progressive_tiles BUNDLE.gltf TEXTURE [--top 90,95,100]\n");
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
    double covered = 0;
    for (float w : weights) covered += w;
    auto psnr = [&](double se) { return 10 * std::log10(255.0 * 255.0 * covered / se); };

    // The baseline ladder as stored.
    std::vector<float> base_d(qualities * tiles, 0);
    for (std::size_t k = 0; k < qualities; ++k) {
      for (std::uint32_t t = 0; t < tiles; ++t) {
        if (!tables.used[t]) continue;
        const TileRect r = tile_rect(tex, t);
        int w = 0, h = 0;
        const auto px = bench::decode_stored_tile(bundle, k, t, ref.channels, w, h);
        base_d[k * tiles + t] = float(weighted_squared_error(px.data(), ref, weights, int(r.x0), int(r.y0), w, h));
      }
    }
    const Hull baseline = equal_slope_curve(base_d, tables.sizes, qualities, tiles, tables.used);

    std::printf("texture %ux%u, %zu tiles; PSNR over the %0.f covered texels at equal bytes, each tile at its equal-slope choice\n", tex.width, tex.height, tiles,
                covered);
    std::printf("%-22s %8s %8s %8s %8s %8s %8s\n", "KB (fetched once)", "200", "350", "500", "750", "1000", "1500");
    auto row = [&](const char* name, const Hull& h) {
      std::printf("%-22s", name);
      for (double kb : {200, 350, 500, 750, 1000, 1500}) {
        const double se = best_within(h, kb * 1000);
        std::printf(" %8s", std::isfinite(se) ? (std::to_string(psnr(se)).substr(0, 5)).c_str() : "-");
      }
      std::printf("\n");
    };
    row("baseline ladder", baseline);
    Hull uniform;  // every used tile at one ladder quality
    for (std::size_t k = 0; k < qualities; ++k) {
      double bytes = 0, se = 0;
      for (std::size_t t = 0; t < tiles; ++t)
        if (tables.used[t]) bytes += tables.size(k, t, tiles), se += base_d[k * tiles + t];
      uniform.bytes.push_back(bytes);
      uniform.se.push_back(se);
    }
    row("  uniform quality", uniform);
    for (int top : tops) {
      // Prefixes of every tile's progressive stream: sizes and errors.
      std::size_t scans = 0;
      std::vector<std::vector<std::uint32_t>> sizes(tiles), shared_sizes(tiles);
      std::vector<std::vector<float>> errors(tiles);
      double header = 0;
      for (std::uint32_t t = 0; t < tiles; ++t) {
        if (!tables.used[t]) continue;
        const TileRect r = tile_rect(tex, t);
        const std::uint8_t* origin = ref.data.data() + (std::size_t(r.y0) * std::size_t(ref.width) + r.x0) * std::size_t(ref.channels);
        const std::vector<std::uint8_t> jpeg = encode_progressive(origin, int(r.width), int(r.height), ref.width * ref.channels, ref.channels, top, planes);
        const ScanLayout layout = scan_layout(jpeg);
        scans = layout.ends.size();
        header += double(layout.header);
        for (std::size_t k = 0; k < layout.ends.size(); ++k) {
          const std::size_t end = layout.ends[k];
          std::vector<std::uint8_t> prefix(jpeg.begin(), jpeg.begin() + std::ptrdiff_t(end));
          prefix.push_back(0xFF);
          prefix.push_back(0xD9);
          int w = 0, h = 0;
          const auto px = decode_jpeg(prefix, ref.channels, w, h);
          sizes[t].push_back(std::uint32_t(end - layout.header));
          shared_sizes[t].push_back(std::uint32_t(end - layout.header - layout.huffman[k]));
          errors[t].push_back(float(weighted_squared_error(px.data(), ref, weights, int(r.x0), int(r.y0), w, h)));
        }
      }
      std::vector<std::uint32_t> s(scans * tiles, 0), s_shared(scans * tiles, 0);
      std::vector<float> d(scans * tiles, 0);
      for (std::size_t t = 0; t < tiles; ++t)
        for (std::size_t k = 0; k < sizes[t].size() && k < scans; ++k)
          s[k * tiles + t] = sizes[t][k], s_shared[k * tiles + t] = shared_sizes[t][k], d[k * tiles + t] = errors[t][k];
      const std::string name = "progressive q" + std::to_string(top) + " (" + std::to_string(scans) + " scans)";
      row(name.c_str(), equal_slope_curve(d, s, scans, tiles, tables.used));
      row("  Huffman not counted", equal_slope_curve(d, s_shared, scans, tiles, tables.used));
      std::printf("  shareable header %.0f bytes a tile\n", header / double(std::count(tables.used.begin(), tables.used.end(), 1)));
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_progressive_tiles: %s\n", e.what());
    return 1;
  }
  return 0;
}
