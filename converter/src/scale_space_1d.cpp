#include "scale_space_1d.h"

#include <cmath>

namespace texmesh {

int window_half_width(double sigma, double sigmas_per_side) {
  if (sigmas_per_side == kFullWindow) return static_cast<int>(std::ceil(4 * sigma)) + 3;
  return std::max(1, static_cast<int>(std::ceil(sigma * sigmas_per_side)));
}

std::vector<double> gaussian_kernel(double sigma, int half_width) {
  // T(n; t) = (1 / 2 pi) * integral of exp(t (cos w - 1)) cos(n w) dw, evaluated as a DFT with enough
  // points that aliasing is far below double precision for every n in the window.
  const double t = sigma * sigma;
  const int m = 4 * (half_width + 1) + 64 + static_cast<int>(8 * sigma);
  std::vector<double> spectrum(static_cast<std::size_t>(m));
  for (int j = 0; j < m; ++j) spectrum[std::size_t(j)] = std::exp(t * (std::cos(2 * M_PI * j / m) - 1));
  std::vector<double> k(std::size_t(2 * half_width + 1));
  double sum = 0;
  for (int n = -half_width; n <= half_width; ++n) {
    double acc = 0;
    for (int j = 0; j < m; ++j) acc += spectrum[std::size_t(j)] * std::cos(2 * M_PI * j * n / m);
    sum += k[std::size_t(n + half_width)] = std::max(0.0, acc / m);
  }
  for (double& v : k) v /= sum;  // a truncated window keeps its mass at 1
  return k;
}

std::vector<double> log_kernel(double sigma, int half_width) {
  const std::vector<double> g = gaussian_kernel(sigma, half_width);
  std::vector<double> k(g.size() + 2, 0.0);  // one sample wider on each side
  for (std::size_t i = 0; i < g.size(); ++i) {
    k[i] += g[i];
    k[i + 1] -= 2 * g[i];
    k[i + 2] += g[i];
  }
  return k;
}

std::vector<double> convolve(const std::vector<double>& signal, const std::vector<double>& kernel, Ends ends) {
  const long n = static_cast<long>(signal.size());
  const long h = static_cast<long>(kernel.size() / 2);
  std::vector<double> out(signal.size(), 0.0);
  if (n == 0) return out;
  const long period = ends == Ends::Wrap ? n : 2 * n;  // mirroring makes a signal of period 2n
  for (long i = 0; i < n; ++i) {
    double acc = 0;
    for (long j = -h; j <= h; ++j) {
      long s = ((i + j) % period + period) % period;
      if (s >= n) s = period - 1 - s;  // mirrored half (a whole-sample reflection: ... 1 0 | 0 1 ...)
      acc += kernel[std::size_t(j + h)] * signal[std::size_t(s)];
    }
    out[std::size_t(i)] = acc;
  }
  return out;
}

int count_zero_crossings(const std::vector<double>& signal, double tolerance, bool circular) {
  int crossings = 0, last_sign = 0, first_sign = 0;
  for (double v : signal) {
    if (std::fabs(v) <= tolerance) continue;
    const int sign = v > 0 ? 1 : -1;
    if (first_sign == 0) first_sign = sign;
    if (last_sign != 0 && sign != last_sign) ++crossings;
    last_sign = sign;
  }
  if (circular && first_sign != 0 && first_sign != last_sign) ++crossings;
  return crossings;
}

}  // namespace texmesh
