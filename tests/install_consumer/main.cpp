// Uses each installed library once: writes a small textured scan, converts it to a bundle (converter),
// checks the bundle against the spec (gltf_ext) and streams it from disk under a time limit (streamer).
// Prints one line and exits 0 when all three agree; 1 otherwise.
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "texmesh/bundle_validation.h"
#include "texmesh/convert.h"
#include "texmesh/image_io.h"
#include "texmesh/stream_session.h"
#include "texmesh/transport.h"

int main(int argc, char** argv) {
  namespace fs = std::filesystem;
  const fs::path work = argc > 1 ? fs::path(argv[1]) : fs::temp_directory_path() / "texmesh-consumer";
  fs::remove_all(work);
  fs::create_directories(work / "scan");
  // A 24x24 height field with its UVs, and a 64x64 texture.
  std::ofstream obj(work / "scan" / "field.obj");
  obj << "mtllib field.mtl\nusemtl skin\n";
  const int n = 24;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) obj << "v " << i << " " << j << " " << ((i * 7 + j * 3) % 5) * 0.1 << "\nvt " << double(i) / n << " " << double(j) / n << "\n";
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const int a = j * (n + 1) + i + 1, b = a + 1, c = a + n + 2, d = a + n + 1;
      obj << "f " << a << "/" << a << " " << b << "/" << b << " " << c << "/" << c << "\nf " << a << "/" << a << " " << c << "/" << c << " " << d << "/" << d << "\n";
    }
  obj.close();
  std::ofstream(work / "scan" / "field.mtl") << "newmtl skin\nmap_Kd skin.png\n";
  texmesh::Pixels skin{64, 64, 3, {}};
  for (int p = 0; p < 64 * 64; ++p) skin.data.insert(skin.data.end(), {std::uint8_t(p % 64 * 4), std::uint8_t(p / 64 * 4), 128});
  texmesh::write_png(work / "scan" / "skin.png", skin);

  texmesh::SilentProgress quiet;
  texmesh::ConvertOptions convert;
  convert.input = work / "scan" / "field.obj";
  convert.outputDir = work / "bundle";
  const texmesh::ConvertResult converted = texmesh::convert(convert, quiet);
  const texmesh::ValidationResult checked = texmesh::validate_bundle(converted.coreFile, {true, {}});
  auto transport = texmesh::make_local_transport(work / "bundle");
  texmesh::StreamOptions stream;
  stream.timeLimit = 5;
  const texmesh::StreamResult streamed = texmesh::stream_bundle(*transport, converted.coreFile.filename().string(), stream, quiet);
  std::printf("converted %zu triangles into %zu levels; %zu violation(s); streamed level %zu of %zu\n", converted.triangles, converted.levels,
              checked.violations.size(), streamed.level, converted.levels);
  return converted.triangles == std::size_t(2 * n * n) && checked.violations.empty() && !streamed.received.meshes.empty() ? 0 : 1;
}
