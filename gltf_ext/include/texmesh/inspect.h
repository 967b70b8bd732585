// A readable summary of a glTF bundle: meshes, materials, textures, buffers and the extension's contents.
#pragma once

#include <nlohmann/json.hpp>

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace texmesh {

struct BundleSummary {
  struct Mesh {
    std::string name;
    std::size_t primitives = 0;
    std::size_t vertices = 0;   // distinct POSITION accessors, summed
    std::size_t triangles = 0;
    std::vector<std::string> attributes;
  };
  struct Material {
    std::string name;
    int baseColorTexture = -1;
    std::vector<double> baseColorFactor;
  };
  struct Texture {
    std::string uri;  // empty when embedded in a GLB
    std::string mimeType;
    int width = 0, height = 0, channels = 0;
    std::uint64_t bytes = 0;
  };
  struct Buffer {
    std::string uri;  // empty for a GLB's binary chunk
    std::uint64_t bytes = 0;
  };
  std::string file;
  std::string generator;
  bool glb = false;
  std::vector<Mesh> meshes;
  std::vector<Material> materials;
  std::vector<Texture> textures;
  std::vector<Buffer> buffers;
  std::vector<std::string> extensionsUsed;
  std::vector<std::string> extensionsRequired;

  // The streaming extension, when present.
  struct LevelRow {
    int scale = 0;
    double sigma = 0;
    std::uint32_t vertices = 0, removed = 0, triangles = 0, featurePoints = 0;
    double errorMax = 0, errorRms = 0;
    std::uint64_t bytes = 0;  // what refining to this level fetches: its new vertices and its indices
  };
  bool hasExtension = false;
  int fallbackLevel = 0;
  std::vector<LevelRow> levels;

  struct TiledTextureRow {
    int texture = -1;
    std::uint32_t width = 0, height = 0, tileWidth = 0, tileHeight = 0, columns = 0, rows = 0, usedTiles = 0;
    std::vector<int> qualities;
    std::vector<std::uint64_t> bytesPerQuality;  // all used tiles at that quality
    struct Scale {
      int defaultQuality = 0, low = 0, high = 0;
      double deltaQ = 0, meanEta = 0;
      std::uint32_t featurePoints = 0;
      std::uint64_t bytesAtMeanEta = 0;  // D_i at Gamma = mean eta, the paper's default
    };
    std::vector<Scale> scales;
    // The rate-distortion tables, when present: PSNR over the reached texels (weighted as the tables
    // say) of every used tile at each quality, of the fallback, and at each lambda row.
    struct RateDistortionRow {
      double lambda = 0;
      std::uint64_t bytes = 0;
      double psnr = 0;
      std::uint32_t keptFallback = 0;  // used tiles that keep the fallback at this slope
    };
    bool hasRateDistortion = false;
    std::string weighting;
    std::uint64_t coveredTexels = 0;
    int mipLevels = 1;  // the mip levels the distortions count
    double fallbackPsnr = 0;
    std::vector<double> psnrPerQuality;
    std::vector<RateDistortionRow> rateDistortion;
    // The progressive stream, when present: its size, and the PSNR (as above) of the texture a client
    // holds when the stream is cut after a tenth, a quarter, half, three quarters and all of its steps'
    // bytes (the last whole step within them).
    struct StreamCut {
      std::uint64_t bytes = 0;  // of the steps' data, the header not counted
      double psnr = 0;
    };
    bool hasProgressive = false;
    std::uint64_t streamBytes = 0, streamHeaderBytes = 0;
    std::uint32_t streamSteps = 0, streamStrips = 0;
    std::vector<StreamCut> streamCuts;
  };
  std::vector<TiledTextureRow> tiledTextures;
};

// Throws UserError when the file cannot be read as glTF.
BundleSummary summarize_bundle(const std::filesystem::path& path);

// The summary as `inspect --json` prints it: every member above, sizes in bytes, PSNR in dB.
nlohmann::json to_json(const BundleSummary& summary);
// The summary as lines for a terminal (sizes in KB = 1000 bytes), ending in a newline.
std::string to_text(const BundleSummary& summary);

}  // namespace texmesh
