// Reduction of an image by any factor with a widened cubic kernel (converter/src/cubic_reduce.cpp).
#pragma once

#include <functional>

#include "texmesh/image_io.h"

namespace texmesh {

// Fills `out` (its size and channels already set, each side no larger than `in`'s) from `in`.
// `progress` hears the output rows done, a strip at a time (and may throw to stop).
void reduce_cubic(const Pixels& in, Pixels& out, const std::function<void(int rows_done, int rows)>& progress);

}  // namespace texmesh
