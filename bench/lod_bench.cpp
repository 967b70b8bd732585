// Levels-of-detail benchmark: time per stage of texmesh's scale-space analysis and level chain, with
// peak memory, side by side with gltfpack (meshoptimizer's simplifier, which also keeps the vertex
// buffer) at the same triangle counts; both results measured by the same surface sampler.
// The ratio of the chain's time to one `gltfpack -si 0.05` run is taken from --repeat rounds of runs, the
// chain and gltfpack alternating (bench::measure; the machine is shared: a figure from one run each,
// minutes apart, moves by 10% either way), as the ratio of their medians. The chain runs on the heap `convert` gives it
// (conversion_heap.h: transparent huge pages, freed memory kept); gltfpack runs as its users run it, with
// the environment this benchmark was started with, and once more per round on huge pages too.
// Usage: bench_lod [--gltfpack PATH] [--threads N] [--repeat N] FILE.obj...
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <map>
#include <stdexcept>
#include <string>

#include "../cli/conversion_heap.h"
#include "../converter/src/surface_distance.h"
#include "harness.h"
#include "texmesh/accessor_data.h"
#include "texmesh/convert.h"
#include "texmesh/gltf_file.h"
#include "texmesh/lod.h"
#include "texmesh/obj_reader.h"

namespace {

using Clock = std::chrono::steady_clock;

// Records how long each step reported through Progress took.
class StageTimer final : public texmesh::Progress {
 public:
  void begin(std::string_view step, std::uint64_t) override {
    step_ = std::string(step);
    start_ = Clock::now();
  }
  void advance(std::uint64_t) override {}
  void end() override { seconds[step_] += std::chrono::duration<double>(Clock::now() - start_).count(); }
  void notice(std::string_view) override {}
  std::map<std::string, double> seconds;

 private:
  std::string step_;
  Clock::time_point start_;
};

// The GLIBC_TUNABLES this benchmark was started with ("" when unset), kept across its restart.
constexpr const char* kStartTunables = "TEXMESH_BENCH_START_TUNABLES";

// Runs argv with GLIBC_TUNABLES set to `tunables` (empty: unset); its wall time, or -1 when it failed.
// `peak_rss_mb`, when given, gets the child's peak RSS.
double run_process(const std::vector<std::string>& argv, const std::string& tunables, double* peak_rss_mb = nullptr) {
  std::fflush(stdout);  // a forked child would print what is still buffered a second time
  const auto t0 = Clock::now();
  const pid_t pid = fork();
  if (pid == 0) {
    if (tunables.empty()) unsetenv("GLIBC_TUNABLES");
    else setenv("GLIBC_TUNABLES", tunables.c_str(), 1);
    std::vector<char*> args;
    for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    freopen("/dev/null", "w", stdout);
    freopen("/dev/null", "w", stderr);
    execvp(args[0], args.data());
    _exit(127);
  }
  int status = 0;
  rusage usage{};
  wait4(pid, &status, 0, &usage);
  if (peak_rss_mb) *peak_rss_mb = double(usage.ru_maxrss) / 1024.0;
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) return -1;
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// Positions and flattened triangles of the first mesh of a glTF/GLB (all primitives).
void mesh_of(const std::filesystem::path& file, std::vector<float>& positions, std::vector<std::uint32_t>& triangles) {
  const tinygltf::Model m = texmesh::load_gltf(file);
  positions.clear();
  triangles.clear();
  for (const auto& p : m.meshes.at(0).primitives) {
    const auto pos = texmesh::read_float_accessor(m, p.attributes.at("POSITION"));
    const auto base = static_cast<std::uint32_t>(positions.size() / 3);
    positions.insert(positions.end(), pos.begin(), pos.end());
    for (std::uint32_t i : texmesh::read_index_accessor(m, p.indices)) triangles.push_back(base + i);
  }
}

}  // namespace

static int run_benchmark(int argc, char** argv) {
  if (!std::getenv(kStartTunables)) {
    const char* start = std::getenv("GLIBC_TUNABLES");
    setenv(kStartTunables, start ? start : "", 1);
    texmesh::cli::restart_with_huge_pages(argv);
  }
  texmesh::cli::keep_freed_memory_for_reuse();
  const std::string start_tunables = std::getenv(kStartTunables);
  const std::string huge_tunables = texmesh::cli::tunables_with_huge_pages(start_tunables.c_str()).value_or(start_tunables);
  const char* chain_tunables = std::getenv("GLIBC_TUNABLES");
  std::string gltfpack = "gltfpack";
  int threads = 0;
  int repeat = 3;
  std::vector<std::string> files;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto count = [&](const std::string& flag) {
      const std::string text = argv[++i];
      std::size_t used = 0;
      int n = -1;
      try {
        n = std::stoi(text, &used);
      } catch (const std::exception&) {
      }
      if (n < 0 || used != text.size()) throw std::runtime_error(flag + " wants a whole number, not '" + text + "'");
      return n;
    };
    if (a == "--gltfpack" && i + 1 < argc) gltfpack = argv[++i];
    else if (a == "--threads" && i + 1 < argc) threads = count(a);
    else if (a == "--repeat" && i + 1 < argc) repeat = std::max(1, count(a));
    else files.push_back(a);
  }
  if (files.empty()) {
    std::fprintf(stderr, "usage: bench_lod [--gltfpack PATH] [--threads N] [--repeat N] FILE.obj...\n");
    return 2;
  }
  const std::vector<double> targets{0.5, 0.25, 0.1, 0.05};
  for (const std::string& file : files) {
    texmesh::SilentProgress quiet;
    const texmesh::Scan scan = texmesh::read_obj(file, {}, quiet);
    texmesh::LodOptions options;
    options.targets = targets;
    options.threads = threads;

    StageTimer timer;
    const auto t0 = Clock::now();
    const texmesh::LodSet lods = texmesh::build_lods(scan.mesh, options, timer);
    const double chain = std::chrono::duration<double>(Clock::now() - t0).count();
    const double rss = texmesh::bench::child_peak_rss_mb([&] {  // before the benchmark's own buffers exist
      texmesh::SilentProgress p;
      texmesh::build_lods(scan.mesh, options, p);
    });
    const double rss_before_chain = texmesh::bench::child_peak_rss_mb([] {});  // the process with the mesh read

    // The original as a plain glTF for gltfpack (no levels, float positions).
    const auto dir = std::filesystem::temp_directory_path() / ("texmesh-bench-lod-" + std::to_string(getpid()));
    texmesh::ConvertOptions plain;
    plain.input = file;
    plain.outputDir = dir / "plain";
    plain.force = true;
    plain.lod.targets = {};
    const auto core = texmesh::convert(plain, quiet).coreFile;

    std::vector<float> original_positions;
    std::vector<std::uint32_t> original_triangles;
    mesh_of(core, original_positions, original_triangles);
    const texmesh::SurfaceErrorMeter meter(original_positions, original_triangles, options.errorSamples, threads);

    std::printf("\n### %s: %zu triangles, %zu vertices\n\n", std::filesystem::path(file).filename().c_str(), scan.mesh.triangleCount(),
                scan.mesh.vertexCount());
    std::printf("texmesh level chain: %.2f s in all (", chain);
    for (const auto& [stage, s] : timer.seconds) std::printf("%s %.2f s; ", stage.c_str(), s);
    std::printf("peak RSS %.0f MB)\n\n", rss);
    std::printf("| target | texmesh triangles | texmesh RMS | texmesh max | gltfpack triangles | gltfpack RMS | gltfpack max | gltfpack s | RMS ratio |\n");
    std::printf("|---|---|---|---|---|---|---|---|---|\n");
    bool gltfpack_ran = true;
    double gltfpack_peak_rss = 0;
    for (double target : targets) {
      // Our level closest to the target, measured again with this meter (the chain's own measure agrees).
      const texmesh::LodLevelInfo* ours = nullptr;
      for (const auto& l : lods.levels)
        if (!ours || std::fabs(double(l.triangleCount) / scan.mesh.triangleCount() - target) <
                         std::fabs(double(ours->triangleCount) / scan.mesh.triangleCount() - target))
          ours = &l;
      std::vector<std::uint32_t> ours_flat;
      for (const auto& p : ours->indices) ours_flat.insert(ours_flat.end(), p.begin(), p.end());
      const texmesh::SurfaceError mine = meter.measure(lods.mesh.positions, ours_flat);

      const auto out = dir / ("gltfpack-" + std::to_string(int(target * 100)) + ".glb");
      char ratio[32];
      std::snprintf(ratio, sizeof ratio, "%g", target);
      double gltfpack_rss = 0;
      const double seconds = run_process({gltfpack, "-i", core.string(), "-o", out.string(), "-si", ratio, "-noq"}, start_tunables, &gltfpack_rss);
      gltfpack_peak_rss = std::max(gltfpack_peak_rss, gltfpack_rss);
      if (seconds < 0) {
        gltfpack_ran = false;
        std::printf("| %g | %u | %.3g | %.3g | gltfpack failed | | | | |\n", target, ours->triangleCount, mine.rms, mine.max);
        continue;
      }
      std::vector<float> gp_positions;
      std::vector<std::uint32_t> gp_triangles;
      mesh_of(out, gp_positions, gp_triangles);
      const texmesh::SurfaceError theirs = meter.measure(gp_positions, gp_triangles);
      std::printf("| %g | %u | %.3g | %.3g | %zu | %.3g | %.3g | %.2f | %.2fx |\n", target, ours->triangleCount, mine.rms, mine.max,
                  gp_triangles.size() / 3, theirs.rms, theirs.max, seconds, theirs.rms > 0 ? mine.rms / theirs.rms : 0.0);
    }
    // Side by side (bench::measure: rounds of each candidate in turn, medians): the chain, then gltfpack
    // at 5% as started and on huge pages.
    const auto out = dir / "gltfpack-timed.glb";
    const std::vector<std::string> gltfpack_5{gltfpack, "-i", core.string(), "-o", out.string(), "-si", "0.05", "-noq"};
    bool gltfpack_failed = false;
    auto gltfpack_with = [&](const std::string& tunables) {
      return [&, tunables] { gltfpack_failed |= run_process(gltfpack_5, tunables) < 0; };
    };
    std::vector<texmesh::bench::Candidate> candidates{{"chain", [&] {
                                                         texmesh::SilentProgress p;
                                                         texmesh::build_lods(scan.mesh, options, p);
                                                       }}};
    if (gltfpack_ran) candidates.insert(candidates.end(), {{"gltfpack", gltfpack_with(start_tunables)}, {"gltfpack huge", gltfpack_with(huge_tunables)}});
    const std::vector<texmesh::bench::Measurement> m = texmesh::bench::measure(candidates, repeat, false);
    std::printf("\nwhole texmesh chain (analysis + %zu levels + error measurement), %d rounds alternating:\n"
                "- chain (GLIBC_TUNABLES=%s) median %.3f s (fastest %.3f)\n",
                lods.levels.size() - 1, repeat, chain_tunables ? chain_tunables : "", m[0].medianSeconds, m[0].minSeconds);
    if (gltfpack_failed) std::printf("gltfpack failed in a timed run: no ratio\n");
    else if (gltfpack_ran)
      for (std::size_t i = 1; i < m.size(); ++i)
        std::printf("- one gltfpack run at 5%% %s (GLIBC_TUNABLES=%s) median %.3f s (fastest %.3f): the chain takes %.2fx the time\n",
                    i == 1 ? "as started" : "on huge pages too", (i == 1 ? start_tunables : huge_tunables).c_str(), m[i].medianSeconds,
                    m[i].minSeconds, m[0].medianSeconds / m[i].medianSeconds);
    const double per_triangle = (rss - rss_before_chain) * 1024 * 1024 / double(scan.mesh.triangleCount());
    std::printf("- memory: the chain's peak RSS %.0f MB, %.0f MB above the process with the mesh read (%.0f bytes a triangle); "
                "gltfpack's peak RSS %.0f MB (the chain %.0f bytes a triangle above it)\n",
                rss, rss - rss_before_chain, per_triangle, gltfpack_peak_rss,
                (rss - gltfpack_peak_rss) * 1024 * 1024 / double(scan.mesh.triangleCount()));
    std::filesystem::remove_all(dir);
    std::fflush(stdout);
  }
  return 0;
}

int main(int argc, char** argv) {
  return texmesh::bench::guarded_main("bench_lod", [&] { return run_benchmark(argc, argv); });
}
