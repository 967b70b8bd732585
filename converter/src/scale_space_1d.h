// One-dimensional scale space (paper, section IV-A and Fig. 4.2): the discrete Gaussian kernel
// (Lindeberg's T(n; t) = exp(-t) I_n(t), t = sigma^2), its Laplacian (the second difference of it),
// convolution with wrapped or mirrored ends, and zero-crossing counts.
//
// The discrete Gaussian, unlike a sampled one, never creates zero-crossings as sigma grows, provided
// the window is wide enough that truncation does not matter (4 sigma + 3 to each side is). The paper's
// narrower window (1.4 sigma to each side) is available for its cylindrical form; it saves time but
// can let zero-crossings appear at coarser scales (docs/scale-space.md measures how often).
#pragma once

#include <vector>

namespace texmesh {

enum class Ends { Wrap, Mirror };

inline constexpr double kFullWindow = 0;  // sigmas_per_side value meaning "wide enough to be exact"

// Half-width in samples: ceil(sigmas_per_side * sigma), or 4 sigma + 3 for kFullWindow.
int window_half_width(double sigma, double sigmas_per_side);

// The discrete Gaussian of standard deviation `sigma` samples over [-half_width, half_width], sum 1.
std::vector<double> gaussian_kernel(double sigma, int half_width);
// Its second difference (the discrete LoG), sum 0.
std::vector<double> log_kernel(double sigma, int half_width);

std::vector<double> convolve(const std::vector<double>& signal, const std::vector<double>& kernel, Ends ends);

// Sign changes between consecutive samples (and between the last and first when `circular`), ignoring
// samples within `tolerance` of zero.
int count_zero_crossings(const std::vector<double>& signal, double tolerance = 0, bool circular = false);

}  // namespace texmesh
