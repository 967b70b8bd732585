#include "texmesh/level_choice.h"

#include <cmath>
#include <numbers>

namespace texmesh {
namespace {
double half_fov(const ViewSetup& v) { return v.fovYDegrees * std::numbers::pi / 360.0; }
}  // namespace

double projected_error_pixels(double error, double distance, const ViewSetup& view) {
  return error * view.viewportHeight / (2 * distance * std::tan(half_fov(view)));
}

std::size_t choose_level(const StreamingExtension& ext, double distance, const ViewSetup& view) {
  for (std::size_t k = 0; k < ext.levels.size(); ++k)
    if (projected_error_pixels(ext.levels[k].error.max, distance, view) < view.pixelThreshold) return k;
  return ext.levels.empty() ? 0 : ext.levels.size() - 1;
}

double framing_distance(const std::array<double, 3>& min, const std::array<double, 3>& max, const ViewSetup& view) {
  double d2 = 0;
  for (int i = 0; i < 3; ++i) d2 += (max[std::size_t(i)] - min[std::size_t(i)]) * (max[std::size_t(i)] - min[std::size_t(i)]);
  const double radius = 0.5 * std::sqrt(d2);
  return radius / std::sin(half_fov(view));
}

}  // namespace texmesh
