// Polygon triangulation by ear clipping in the polygon's best-fit plane, so concave faces come out
// right. Repeated corners (a closing duplicate, a polygon written out several times over) are dropped first.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

namespace texmesh {

// `polygon` holds position indices into `positions` (xyz). Appends triangles as offsets into `polygon`
// (0..n-1), wound like the polygon. Always terminates; a polygon that is not simple still yields n-2
// triangles covering it. Returns the number of triangles appended.
std::size_t triangulate_polygon(std::span<const std::uint32_t> polygon, const std::vector<float>& positions,
                                std::vector<std::uint32_t>& triangles);

}  // namespace texmesh
