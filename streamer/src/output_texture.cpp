#include "output_texture.h"

#include <algorithm>
#include <set>

namespace texmesh {

OutputTexture output_texture(const TextureCanvas& canvas, const TransferOutcome& outcome, int texture, int stream_quality) {
  OutputTexture out;
  std::set<std::uint32_t> tiles;
  for (const TileEvent& e : outcome.events) {
    if (e.texture != texture || e.cancelled || !e.fault.empty()) continue;
    tiles.insert(e.tile);
    out.quality = std::max(out.quality, e.scans ? stream_quality : e.quality);
  }
  out.tiles = tiles.size();
  if (out.tiles > 0) out.jpeg = canvas.encode_jpeg(out.quality);
  return out;
}

}  // namespace texmesh
