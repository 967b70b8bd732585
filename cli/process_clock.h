// The user's clock: how long ago this process started, as the kernel recorded it (so the dynamic
// loader's work before main counts too), and what writing a stream's output is planned to cost.
#pragma once

#include <cstdint>

namespace texmesh::cli {

// Seconds since the kernel started this process (clock-tick resolution, rounded toward an earlier start);
// the time since main began when /proc cannot tell.
double seconds_since_process_start();

// Seconds to plan for assembling and writing a received GLB whose textures hold `texels` texels: a JPEG
// encode of that size, calibrated on this machine now, with a margin for the mesh and the file writes.
double planned_output_seconds(std::uint64_t texels);

}  // namespace texmesh::cli
