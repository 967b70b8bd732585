// Texture tile benchmarks.
//   bench_tiles fragments IMAGE...  The paper's fragmentation experiment (section V-A, Fig. 5.3 to 5.6):
//       for square images of 256^2 to 4096^2 (a centre crop of each input, resized), n = 2^2 to 16^2
//       fragments and qualities 10 to 100, the bytes of all fragments over the bytes of one JPEG of the
//       whole image at the same quality, as standard JPEG files and with shared tables.
//   bench_tiles ladder IMAGE SIDE...  The quality ladder (19 qualities x 256 tiles) of the image resized
//       to SIDE^2, with all cores, against one TurboJPEG encode of the whole image at quality 75 in the
//       same run: megapixels per second per core, and the ladder's peak RSS; then the same ladder measuring
//       every tile's distortion as convert does (each encode decoded and compared), interleaved with it.
//   bench_tiles files DIR...  What a tile file costs the kernel, beside what a system call that does
//       nothing costs: 4,864 files of 1,500 bytes (a 2048^2 texture's 256 tiles at 19 qualities) created in
//       19 folders under each DIR, on one thread (open, write and close timed apart) and on two.
//   bench_tiles weights SCAN SIDE  The texels a scan's triangles cover on a SIDE^2 texture, as runs
//       along the rows (texels_reached), against every centre in each triangle's box tested one by one
//       (the reference, as the converter did before), interleaved; then texel_weights on one thread and
//       on all. The two coverages are checked equal.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdlib>
#include <cstdio>
#include <filesystem>
#include <string>
#include <thread>

#include <fcntl.h>
#include <sys/syscall.h>
#include <unistd.h>

#include "texmesh/jpeg_codec.h"
#include "../converter/src/jpeg_ladder.h"
#include "../converter/src/parallel.h"
#include "../converter/src/texel_runs.h"
#include "../converter/src/tile_grid.h"
#include "../converter/test/texels_by_centre.h"
#include "harness.h"
#include "texmesh/image_io.h"
#include "texmesh/progress.h"
#include "texmesh/scan_reader.h"

namespace {

using namespace texmesh;
using Clock = std::chrono::steady_clock;

Pixels rgb(const Pixels& in) {
  if (in.channels == 3) return in;
  Pixels out{in.width, in.height, 3, std::vector<std::uint8_t>(std::size_t(in.width) * std::size_t(in.height) * 3)};
  for (std::size_t i = 0; i < std::size_t(in.width) * std::size_t(in.height); ++i)
    for (int k = 0; k < 3; ++k) out.data[i * 3 + std::size_t(k)] = in.data[i * std::size_t(in.channels) + std::size_t(std::min(k, in.channels - 1))];
  return out;
}

// The centre square of the image, resized to side x side (up or down).
Pixels square(const Pixels& in, int side) {
  const int s = std::min(in.width, in.height);
  Pixels crop{s, s, in.channels, std::vector<std::uint8_t>(std::size_t(s) * std::size_t(s) * std::size_t(in.channels))};
  const int x0 = (in.width - s) / 2, y0 = (in.height - s) / 2;
  for (int y = 0; y < s; ++y)
    std::copy_n(&in.data[(std::size_t(y0 + y) * std::size_t(in.width) + std::size_t(x0)) * std::size_t(in.channels)], std::size_t(s) * std::size_t(in.channels),
                &crop.data[std::size_t(y) * std::size_t(s) * std::size_t(in.channels)]);
  if (s == side) return crop;
  if (s > side) return resize_to_fit(crop, side);
  // Upscale by repeating texels (a bench input, not a picture)
  Pixels up{side, side, crop.channels, std::vector<std::uint8_t>(std::size_t(side) * std::size_t(side) * std::size_t(crop.channels))};
  for (int y = 0; y < side; ++y)
    for (int x = 0; x < side; ++x)
      for (int k = 0; k < crop.channels; ++k)
        up.data[(std::size_t(y) * std::size_t(side) + std::size_t(x)) * std::size_t(crop.channels) + std::size_t(k)] =
            crop.data[(std::size_t(y * s / side) * std::size_t(s) + std::size_t(x * s / side)) * std::size_t(crop.channels) + std::size_t(k)];
  return up;
}

Pixels load(const std::string& file) {
  TextureImage image = probe_image(file, file, 0);
  return rgb(load_pixels(image));
}

int fragments(const std::vector<std::string>& files) {
  JpegEncoder encoder;
  std::printf("| image | size | quality | one JPEG bytes | n=4 files | n=16 files | n=64 files | n=256 files | n=4 shared | n=16 shared | n=64 shared | n=256 shared |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (const std::string& file : files) {
    const Pixels source = load(file);
    for (int side : {256, 512, 1024, 2048, 4096}) {
      const Pixels px = square(source, side);
      for (int q = 10; q <= 100; q += 10) {
        const std::size_t whole = encoder.encode({px.data.data(), side, side, side * 3, 3}, q).size();
        double files_ratio[4], shared_ratio[4];
        int col = 0;
        for (int n : {2, 4, 8, 16}) {
          const int t = side / n;
          std::size_t plain = 0, shared = 0, tables = 0;
          for (int y = 0; y < n; ++y)
            for (int x = 0; x < n; ++x) {
              const auto jpeg = encoder.encode({&px.data[(std::size_t(y * t) * std::size_t(side) + std::size_t(x * t)) * 3], t, t, side * 3, 3}, q);
              const JpegParts parts = split_jpeg_tables(jpeg);
              plain += jpeg.size();
              shared += parts.tile.size();
              tables = parts.tables.size();
            }
          files_ratio[col] = double(plain) / double(whole);
          shared_ratio[col] = double(shared + tables) / double(whole);  // the tables are sent once
          ++col;
        }
        std::printf("| %s | %d | %d | %zu | %.3f | %.3f | %.3f | %.3f | %.3f | %.3f | %.3f | %.3f |\n", std::filesystem::path(file).filename().c_str(), side, q,
                    whole, files_ratio[0], files_ratio[1], files_ratio[2], files_ratio[3], shared_ratio[0], shared_ratio[1], shared_ratio[2], shared_ratio[3]);
      }
      std::fflush(stdout);
    }
  }
  return 0;
}

int ladder(const std::string& file, const std::vector<int>& sides) {
  const Pixels source = load(file);
  const int threads = hardware_threads(0);
  std::printf("| size | one JPEG q75, MP/s (1 core) | ladder: 19 qualities x tiles, s | ladder MP/s per core (%d cores) | ratio | ladder peak RSS MB "
              "| with distortions, s | over the ladder |\n", threads);
  std::printf("|---|---|---|---|---|---|---|---|\n");
  for (int side : sides) {
    const Pixels px = square(source, side);
    const double mp = double(side) * side / 1e6;
    JpegEncoder encoder;
    // The reference is short: the median of 7 runs, interleaved with nothing else.
    std::vector<double> singles;
    for (int r = 0; r < 7; ++r) {
      const auto t0 = Clock::now();
      encoder.encode({px.data.data(), side, side, side * 3, 3}, 75);
      singles.push_back(std::chrono::duration<double>(Clock::now() - t0).count());
    }
    std::sort(singles.begin(), singles.end());
    const double single = singles[singles.size() / 2];
    const auto dir = std::filesystem::temp_directory_path() / ("texmesh-bench-ladder-" + std::to_string(getpid()));
    LadderJob job;
    job.pixels = &px;
    job.grid = plan_tile_grid(side, side, {});
    for (int q = 10; q <= 100; q += 5) job.qualities.push_back(q);
    job.used.assign(std::size_t(job.grid.count()), 1);
    job.folder = dir;
    job.tileUri = "q{q}/{x}_{y}.jpg";
    job.tablesUri = "q{q}/tables.jpg";
    job.packUri = "q{q}.pack";
    job.separateFiles = std::getenv("TEXMESH_BENCH_PACKS_ONLY") == nullptr;
    SilentProgress quiet;
    const std::vector<float> weights(std::size_t(side) * std::size_t(side), 1.0f);
    LadderJob measured = job;
    measured.weights = &weights;
    std::vector<double> ladders, with_distortions;
    for (int r = 0; r < 3; ++r) {
      for (LadderJob* j : {&job, &measured}) {
        const auto t1 = Clock::now();
        encode_ladder(*j, quiet);
        (j == &job ? ladders : with_distortions).push_back(std::chrono::duration<double>(Clock::now() - t1).count());
        std::filesystem::remove_all(dir);
      }
    }
    std::sort(ladders.begin(), ladders.end());
    std::sort(with_distortions.begin(), with_distortions.end());
    const double ladder_s = ladders[1], measured_s = with_distortions[1];
    const double rss = bench::child_peak_rss_mb([&] {
      SilentProgress q;
      encode_ladder(job, q);
      std::filesystem::remove_all(dir);
    });
    const double per_core = 19 * mp / ladder_s / threads, reference = mp / single;
    std::printf("| %d^2 | %.1f | %.2f | %.1f | %.2fx | %.0f | %.2f | %.2fx |\n", side, reference, ladder_s, per_core, per_core / reference, rss, measured_s,
                measured_s / ladder_s);
    std::fflush(stdout);
  }
  return 0;
}

// The ladder's file creation alone: 19 folders of 256 tiles, each file opened, written and closed as
// jpeg_ladder.cpp does.
int files(const std::vector<std::string>& roots) {
  constexpr int kQualities = 19, kTiles = 256;
  constexpr long kCalls = 200000;
  const auto c0 = Clock::now();
  for (long i = 0; i < kCalls; ++i) syscall(SYS_getppid);
  const double call_us = std::chrono::duration<double>(Clock::now() - c0).count() / kCalls * 1e6;
  std::printf("a system call that does nothing (getppid): %.2f us\n\n", call_us);
  std::printf("| folder | one thread, us a file | open | write | close | two threads, us of wall time a file |\n|---|---|---|---|---|---|\n");
  const std::vector<char> bytes(1500, 'x');
  for (const std::string& root : roots) {
    const auto dir = std::filesystem::path(root) / ("texmesh-bench-files-" + std::to_string(getpid()));
    double split[3] = {0, 0, 0};  // open, write, close on the first thread
    auto create = [&](int threads) {
      std::filesystem::remove_all(dir);
      for (int q = 0; q < kQualities; ++q) std::filesystem::create_directories(dir / ("q" + std::to_string(q)));
      std::fill_n(split, 3, 0.0);
      std::atomic<bool> failed = false;
      auto work = [&](int id) {
        for (int t = id; t < kTiles; t += threads)
          for (int q = 0; q < kQualities; ++q) {
            const std::string path = (dir / ("q" + std::to_string(q)) / (std::to_string(t % 16) + "_" + std::to_string(t / 16) + ".jpg")).string();
            const auto a = Clock::now();
            const int fd = open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
            const auto b = Clock::now();
            const bool written = fd >= 0 && write(fd, bytes.data(), bytes.size()) == ssize_t(bytes.size());
            const auto c = Clock::now();
            if (fd >= 0) close(fd);
            if (!written) {
              failed = true;  // reported once the threads are joined
              return;
            }
            if (id == 0) {
              split[0] += std::chrono::duration<double>(b - a).count(), split[1] += std::chrono::duration<double>(c - b).count();
              split[2] += std::chrono::duration<double>(Clock::now() - c).count();
            }
          }
      };
      const auto t0 = Clock::now();
      std::vector<std::thread> workers;
      for (int id = 1; id < threads; ++id) workers.emplace_back(work, id);
      work(0);
      for (auto& w : workers) w.join();
      if (failed) throw std::runtime_error(dir.string() + ": cannot create and write the files there");
      return std::chrono::duration<double>(Clock::now() - t0).count() / (kQualities * kTiles) * 1e6;
    };
    double one = 1e9, two = 1e9, best_split[3] = {0, 0, 0};
    for (int round = 0; round < 3; ++round) {  // the fastest of three, alternating
      const double t = create(1);
      if (t < one) one = t, std::copy_n(split, 3, best_split);
      two = std::min(two, create(2));
    }
    std::filesystem::remove_all(dir);
    const double per_file = 1e6 / (kQualities * kTiles);
    std::printf("| %s | %.1f | %.1f | %.1f | %.1f | %.1f |\n", root.c_str(), one, best_split[0] * per_file, best_split[1] * per_file, best_split[2] * per_file, two);
  }
  return 0;
}

int weights(const std::string& scan_path, int side) {
  SilentProgress progress;
  const Scan scan = read_scan(scan_path, {}, progress, std::filesystem::temp_directory_path() / "bench_tiles_weights");
  std::vector<std::uint32_t> triangles;
  for (const auto& primitive : scan.mesh.primitives) triangles.insert(triangles.end(), primitive.indices.begin(), primitive.indices.end());
  const std::span<const float> uv = scan.mesh.texcoords;
  std::vector<std::uint8_t> by_runs, by_centre(std::size_t(side) * std::size_t(side));
  auto tested = [&] {
    std::fill(by_centre.begin(), by_centre.end(), std::uint8_t(0));
    for (std::size_t i = 0; i + 2 < triangles.size(); i += 3)
      for_each_texel_by_centre(side, side, uv_triangle(uv, &triangles[i]), [&](long x, long y) {
        by_centre[wrapped_texel_index(x, y, side, side)] = 1;
      });
  };
  const auto m = bench::measure({{"runs", [&] { by_runs = texels_reached(side, side, uv, triangles); }},
                                 {"every centre", tested},
                                 {"weights, 1 thread", [&] { (void)texel_weights(side, side, uv, scan.mesh.positions, triangles, true, 1); }},
                                 {"weights, all cores", [&] { (void)texel_weights(side, side, uv, scan.mesh.positions, triangles, true, 0); }}},
                                7, false);
  if (by_runs != by_centre) throw std::runtime_error("the runs cover other texels than the centres tested one by one");
  std::printf("%zu triangles on %d^2 texels (median of 7, ms): runs %.1f, every centre %.1f: %.2fx; texel_weights %.1f on 1 thread, %.1f on all\n",
              triangles.size() / 3, side, m[0].medianSeconds * 1e3, m[1].medianSeconds * 1e3, m[0].medianSeconds / m[1].medianSeconds,
              m[2].medianSeconds * 1e3, m[3].medianSeconds * 1e3);
  return 0;
}

}  // namespace

static int run_benchmark(int argc, char** argv) {
  const std::string mode = argc > 1 ? argv[1] : "";
  if (mode == "fragments" && argc > 2) return fragments({argv + 2, argv + argc});
  if (mode == "ladder" && argc > 3) {
    std::vector<int> sides;
    for (int i = 3; i < argc; ++i) sides.push_back(std::stoi(argv[i]));
    return ladder(argv[2], sides);
  }
  if (mode == "weights" && argc == 4) return weights(argv[2], std::stoi(argv[3]));
  if (mode == "files" && argc > 2) return files({argv + 2, argv + argc});
  std::fprintf(stderr, "usage: bench_tiles fragments IMAGE... | bench_tiles ladder IMAGE SIDE... | bench_tiles weights SCAN SIDE | bench_tiles files DIR...\n");
  return 2;
}

int main(int argc, char** argv) {
  return texmesh::bench::guarded_main("bench_tiles", [&] { return run_benchmark(argc, argv); });
}
