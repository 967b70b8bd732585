// Reduction of an image by any factor with a widened cubic kernel (converter/src/cubic_reduce.cpp).
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>

#include "texmesh/image_io.h"

namespace texmesh {

// Fills `out` (its size and channels already set, each side no larger than `in`'s) from `in`.
// `progress` hears the output rows done, a strip at a time (and may throw to stop).
void reduce_cubic(const Pixels& in, Pixels& out, const std::function<void(int rows_done, int rows)>& progress);

namespace cubic {
struct Passes;
}

namespace detail {
// reduce_cubic with the given inner loops (the test holds the portable and the AVX2 ones to the same bytes).
void reduce_cubic_with(const Pixels& in, Pixels& out, const std::function<void(int rows_done, int rows)>& progress, const cubic::Passes& passes);
}  // namespace detail

}  // namespace texmesh
