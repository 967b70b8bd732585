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

namespace detail {
// sums[i] += wa * a[i] + wb * b[i] for i < n: the filter down the columns, two source rows at a time; the
// portable loop and, on x86-64, the AVX2 one reduce_cubic uses where the CPU has it (the test holds the
// two to the same sums).
void add_two_rows_any(std::int32_t* sums, const std::uint8_t* a, const std::uint8_t* b, std::int16_t wa, std::int16_t wb, std::size_t n);
#if defined(__x86_64__)
__attribute__((target("avx2"))) void add_two_rows_avx2(std::int32_t* sums, const std::uint8_t* a, const std::uint8_t* b, std::int16_t wa, std::int16_t wb,
                                                       std::size_t n);
#endif
}  // namespace detail

}  // namespace texmesh
