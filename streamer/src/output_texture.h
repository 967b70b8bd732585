// The texture the received GLB carries: the assembled canvas as one JPEG at the highest quality any of its
// tiles arrived at. Tiles share the canvas's 4:2:0 block grid (their sides are multiples of 16), so a
// tile re-encoded at its own quality comes back almost unchanged, and one re-encoded at a higher quality
// loses less still: docs/streaming.md measures it against the assembled tiles.
#pragma once

#include <cstdint>
#include <vector>

#include "texmesh/simulation.h"
#include "texture_canvas.h"

namespace texmesh {

struct OutputTexture {
  std::vector<std::uint8_t> jpeg;  // empty when no tile of the texture arrived (the fallback stays)
  int quality = 0;
  std::size_t tiles = 0;           // tiles of this texture delivered
};

// `stream_quality`: the quality for tiles that came as steps of the progressive stream (which has no
// ladder quality of its own).
OutputTexture output_texture(const TextureCanvas& canvas, const TransferOutcome& outcome, int texture, int stream_quality);

}  // namespace texmesh
