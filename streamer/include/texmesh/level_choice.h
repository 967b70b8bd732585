// Which level of detail a viewer needs (spec/README.md, "Streaming client", step 2): each level's
// geometric error projected to the screen, the coarsest below a pixel threshold.
#pragma once

#include <array>
#include <cstddef>

#include "texmesh/extension.h"

namespace texmesh {

struct ViewSetup {
  double fovYDegrees = 45;
  double viewportHeight = 1080;  // pixels
  double pixelThreshold = 1;
};

// Pixels that `error` model units span at `distance` model units from the camera.
double projected_error_pixels(double error, double distance, const ViewSetup& view);

// The coarsest level whose geometricError.max projects below the threshold; the finest when none does.
std::size_t choose_level(const StreamingExtension& ext, double distance, const ViewSetup& view);

// The distance at which a bounding box's enclosing sphere just fills the vertical field of view: where a
// viewer that frames the whole model sees it.
double framing_distance(const std::array<double, 3>& min, const std::array<double, 3>& max, const ViewSetup& view);

}  // namespace texmesh
