#include "process_clock.h"

#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "texmesh/jpeg_codec.h"

namespace texmesh::cli {
namespace {

const auto g_main_start = std::chrono::steady_clock::now();

// Field 22 of /proc/self/stat: the start time in clock ticks since boot (after the command name, which
// may hold spaces and parentheses, hence the last ')').
bool start_ticks(unsigned long long& ticks) {
  std::ifstream in("/proc/self/stat");
  std::string stat((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto close = stat.rfind(')');
  if (close == std::string::npos) return false;
  std::istringstream fields(stat.substr(close + 2));
  std::string field;
  for (int k = 3; k <= 22; ++k)
    if (!(fields >> field)) return false;
  try {
    ticks = std::stoull(field);
  } catch (const std::exception&) {
    return false;
  }
  return true;
}

}  // namespace

double seconds_since_process_start() {
  const double since_main = std::chrono::duration<double>(std::chrono::steady_clock::now() - g_main_start).count();
  unsigned long long ticks = 0;
  timespec boot{};
  const long hz = sysconf(_SC_CLK_TCK);
  if (!start_ticks(ticks) || hz <= 0 || clock_gettime(CLOCK_BOOTTIME, &boot) != 0) return since_main;
  const double since_start = double(boot.tv_sec) + double(boot.tv_nsec) * 1e-9 - double(ticks) / double(hz);
  // A clock that disagrees wildly (a container with another idea of boot) is not believed.
  return since_start >= since_main && since_start < since_main + 5 ? since_start : since_main;
}

double planned_output_seconds(std::uint64_t texels) {
  constexpr int side = 256;
  std::vector<std::uint8_t> rgb(std::size_t(side) * side * 3);
  for (std::size_t i = 0; i < rgb.size(); ++i) rgb[i] = std::uint8_t((i * 2654435761u) >> 26) + std::uint8_t(i / (side * 3));  // texture-like detail
  JpegEncoder encoder;
  double best = 1e9;
  for (int k = 0; k < 3; ++k) {
    const auto t0 = std::chrono::steady_clock::now();
    encoder.encode({rgb.data(), side, side, side * 3, 3}, 100);  // the costliest quality the output may take
    best = std::min(best, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  const double encode = best * double(texels) / double(side * side);
  // Twice the encode (a busy machine, the GLB's copy of the image) and 40 ms for the mesh and the writes.
  return 2 * encode + 0.04;
}

}  // namespace texmesh::cli
