// Streamer benchmarks, each side by side with a reference in the same process:
//  1. scheduling: the cost per tile of every policy over a real bundle's plan (a whole simulated transfer
//     on a constant link, divided by its requests), against decoding one of its tiles with TurboJPEG;
//  2. assembly: 256 abbreviated tiles of a 4096^2 texture spliced with their shared tables, decoded and
//     pasted into the canvas, against decoding the whole image once as one JPEG of the same quality.
// Usage: bench_streamer BUNDLE.gltf IMAGE [--quality 80] [--repetitions 5]
#include <cstdio>
#include <cstdlib>
#include <string>

#include "harness.h"
#include "texmesh/image_io.h"
#include "texmesh/jpeg_codec.h"
#include "texmesh/simulation.h"
#include "texmesh/streaming_bundle_file.h"
#include "texmesh/tile_plan.h"
#include "texture_canvas.h"

namespace {

using namespace texmesh;

Pixels rgb_square(const std::string& file, int side) {
  Pixels in = load_pixels(probe_image(file, file, 0));
  if (in.width != side || in.height != side) in = resize_to_fit(in, side);
  Pixels out{in.width, in.height, 3, std::vector<std::uint8_t>(std::size_t(in.width) * std::size_t(in.height) * 3)};
  for (std::size_t i = 0; i < std::size_t(in.width) * std::size_t(in.height); ++i)
    for (int k = 0; k < 3; ++k) out.data[i * 3 + std::size_t(k)] = in.data[i * std::size_t(in.channels) + std::size_t(std::min(k, in.channels - 1))];
  return out;
}

void scheduling(const std::string& bundle_path, int repetitions) {
  const StreamingBundle bundle = load_streaming_bundle(bundle_path);
  const std::size_t level = bundle.ext.levels.size() - 1;
  // A link that carries the default qualities in exactly T0: the policies have work to do either way.
  TilePlan probe = plan_tiles(bundle.ext, bundle.tables, level, 10, 1);
  const double beta0 = double(probe.defaultBytes) / 10;
  const TilePlan plan = plan_tiles(bundle.ext, bundle.tables, level, 10, beta0);
  const BandwidthTrace link = BandwidthTrace::constant(beta0 * 0.8);

  // The reference: one tile's decode, the work every received tile costs the client anyway.
  const TiledTexture& tex = bundle.ext.textures.front();
  std::printf("scheduling over %s: %zu tiles, link at 0.8x beta0 = %.1f KB/s (KB = 1000 bytes)\n\n", bundle_path.c_str(), plan.items.size(), beta0 * 0.8 / 1000);
  std::printf("| policy | requests | median us per request | vs decoding one %ux%u tile | peak RSS MB |\n|---|---|---|---|---|\n", tex.tileWidth, tex.tileHeight);
  JpegEncoder encoder;
  std::vector<std::uint8_t> tile_pixels(std::size_t(tex.tileWidth) * tex.tileHeight * 3);
  for (std::size_t i = 0; i < tile_pixels.size(); ++i) tile_pixels[i] = std::uint8_t((i * 2654435761u) >> 24);  // noise: a costly tile
  const std::vector<std::uint8_t> tile_jpeg = encoder.encode({tile_pixels.data(), int(tex.tileWidth), int(tex.tileHeight), int(tex.tileWidth) * 3, 3}, 80);

  std::vector<bench::Candidate> candidates;
  std::vector<std::size_t> requests;
  for (SchedulePolicy p : {SchedulePolicy::Static, SchedulePolicy::Paper, SchedulePolicy::Smoothed, SchedulePolicy::Equal, SchedulePolicy::Deadline, SchedulePolicy::RateDistortion}) {
    requests.push_back(simulate_transfer(plan, p, link, 0, 0).events.size());
    candidates.push_back({policy_name(p), [&plan, &link, p] { simulate_transfer(plan, p, link, 0, 0); }});
  }
  candidates.push_back({"decode one tile", [&tile_jpeg] {
                          int w = 0, h = 0;
                          decode_jpeg(tile_jpeg, 3, w, h);
                        }});
  const auto m = bench::measure(candidates, repetitions);
  const double decode = m.back().medianSeconds;
  for (std::size_t i = 0; i + 1 < m.size(); ++i) {
    const double per_request = m[i].medianSeconds / double(requests[i]);
    std::printf("| %s | %zu | %.2f | %.3fx | %.0f |\n", m[i].name.c_str(), requests[i], per_request * 1e6, per_request / decode, m[i].peakRssMB);
  }
  std::printf("| (decode one tile) | 1 | %.2f | 1.000x | %.0f |\n\n", decode * 1e6, m.back().peakRssMB);
}

void assembly(const std::string& image_file, int quality, int repetitions) {
  const int side = 4096, n = 16, tile = side / n;
  const Pixels image = rgb_square(image_file, side);
  JpegEncoder encoder;
  const std::vector<std::uint8_t> whole = encoder.encode({image.data.data(), side, side, side * 3, 3}, quality);
  std::vector<std::uint8_t> tables;
  std::vector<std::vector<std::uint8_t>> tiles;
  std::size_t tile_bytes = 0;
  for (int ty = 0; ty < n; ++ty)
    for (int tx = 0; tx < n; ++tx) {
      const std::uint8_t* origin = &image.data[(std::size_t(ty * tile) * side + std::size_t(tx * tile)) * 3];
      JpegParts parts = split_jpeg_tables(encoder.encode({origin, tile, tile, side * 3, 3}, quality));
      tables = std::move(parts.tables);
      tile_bytes += parts.tile.size();
      tiles.push_back(std::move(parts.tile));
    }
  std::printf("assembly of %dx%d tiles of a %dx%d texture (%s, quality %d): tiles %.1f KB + tables %zu B, one JPEG %.1f KB\n\n", n, n, side, side,
              image_file.c_str(), quality, tile_bytes / 1000.0, tables.size(), whole.size() / 1000.0);
  const auto m = bench::measure(
      {{"256 tiles spliced, decoded, pasted",
        [&] {
          TextureCanvas canvas(side, side, {});
          for (int t = 0; t < n * n; ++t) {
            int w = 0, h = 0;
            canvas.paste((t % n) * tile, (t / n) * tile, tile, tile, decode_jpeg(splice_jpeg_tables(tables, tiles[std::size_t(t)]), 3, w, h));
          }
        }},
       {"one JPEG decoded (TurboJPEG)",
        [&] {
          int w = 0, h = 0;
          decode_jpeg(whole, 3, w, h);
        }}},
      repetitions);
  std::printf("| candidate | median s | min s | vs one decode | peak RSS MB |\n|---|---|---|---|---|\n");
  for (const auto& r : m)
    std::printf("| %s | %.3f | %.3f | %.2fx | %.0f |\n", r.name.c_str(), r.medianSeconds, r.minSeconds, r.medianSeconds / m.back().medianSeconds, r.peakRssMB);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: bench_streamer BUNDLE.gltf IMAGE [--quality 80] [--repetitions 5]\n");
    return 2;
  }
  int quality = 80, repetitions = 5;
  for (int i = 3; i + 1 < argc; i += 2) {
    const std::string flag = argv[i];
    if (flag == "--quality") quality = std::atoi(argv[i + 1]);
    else if (flag == "--repetitions") repetitions = std::atoi(argv[i + 1]);
  }
  try {
    scheduling(argv[1], repetitions);
    assembly(argv[2], quality, repetitions);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_streamer: %s\n", e.what());
    return 2;
  }
  return 0;
}
