// The rd policy's scheduler (tile_scheduler.h); make_scheduler picks it.
#pragma once

#include <memory>

#include "texmesh/tile_scheduler.h"

namespace texmesh {

std::unique_ptr<TileScheduler> make_rate_distortion_scheduler(const TilePlan& plan, double base_share);

}  // namespace texmesh
