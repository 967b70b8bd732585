// Ingestion benchmark: texmesh's OBJ reader (parse, triangulate, weld seams, compute normals, probe
// textures) against tinyobjloader reading the same file, side by side in one process.
// Usage: bench_ingest [--repetitions N] FILE.obj...
#include <tiny_obj_loader.h>

#include <cstdio>
#include <filesystem>
#include <string>

#include "harness.h"
#include "texmesh/obj_reader.h"

static int run_benchmark(int argc, char** argv) {
  int repetitions = 5;
  std::vector<std::string> files;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--repetitions" && i + 1 < argc) repetitions = std::stoi(argv[++i]);
    else files.push_back(a);
  }
  if (files.empty()) {
    std::fprintf(stderr, "usage: bench_ingest [--repetitions N] FILE.obj...\n");
    return 2;
  }
  std::printf("| input | MB | triangles | reader | median s | MB/s | Mtri/s | peak RSS MB | time vs tinyobjloader |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|\n");
  for (const std::string& file : files) {
    const double mb = double(std::filesystem::file_size(file)) / 1e6;
    std::size_t triangles = 0;
    texmesh::bench::Candidate ours{"texmesh read_obj", [&] {
                                     texmesh::SilentProgress progress;
                                     triangles = texmesh::read_obj(file, {}, progress).mesh.triangleCount();
                                   }};
    texmesh::bench::Candidate reference{"tinyobjloader", [&] {
                                          tinyobj::ObjReaderConfig config;
                                          config.triangulate = true;
                                          tinyobj::ObjReader reader;
                                          if (!reader.ParseFromFile(file, config)) std::fprintf(stderr, "tinyobjloader: %s\n", reader.Error().c_str());
                                        }};
    const auto m = texmesh::bench::measure({ours, reference}, repetitions);
    for (const auto& r : m)
      std::printf("| %s | %.1f | %zu | %s | %.3f | %.1f | %.2f | %.0f | %.2fx |\n", std::filesystem::path(file).filename().c_str(), mb,
                  triangles, r.name.c_str(), r.medianSeconds, mb / r.medianSeconds, double(triangles) / r.medianSeconds / 1e6,
                  r.peakRssMB, r.medianSeconds / m[1].medianSeconds);
    std::fflush(stdout);
  }
  return 0;
}

int main(int argc, char** argv) {
  return texmesh::bench::guarded_main("bench_ingest", [&] { return run_benchmark(argc, argv); });
}
