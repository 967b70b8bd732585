#include "units.h"

#include <cmath>
#include <cstdlib>
#include <utility>

#include "texmesh/user_error.h"

namespace texmesh::cli {
namespace {

// The number at the front and the unit after it.
std::pair<double, std::string> split(const std::string& text, const std::string& option) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (end == text.c_str() || !std::isfinite(v)) throw UserError(option + " '" + text + "': expected a number with a unit");
  return {v, std::string(end)};
}

}  // namespace

double parse_seconds(const std::string& text, const std::string& option) {
  const auto [v, unit] = split(text, option);
  double s = 0;
  if (unit == "s" || unit.empty()) s = v;
  else if (unit == "ms") s = v / 1000;
  else if (unit == "min") s = v * 60;
  else throw UserError(option + " '" + text + "': unknown unit '" + unit + "' (use s, ms or min)");
  if (!(s > 0)) throw UserError(option + " '" + text + "': must be positive");
  return s;
}

double parse_bytes_per_second(const std::string& text, const std::string& option) {
  const auto [v, unit] = split(text, option);
  double b = 0;
  if (unit == "B/s") b = v;
  else if (unit == "KB/s" || unit == "kB/s") b = v * 1e3;
  else if (unit == "MB/s") b = v * 1e6;
  else if (unit == "kbit/s" || unit == "Kbit/s") b = v * 1e3 / 8;
  else if (unit == "Mbit/s") b = v * 1e6 / 8;
  else throw UserError(option + " '" + text + "': unknown unit '" + unit + "' (use B/s, KB/s, MB/s, kbit/s or Mbit/s; KB = 1000 bytes)");
  if (!(b > 0)) throw UserError(option + " '" + text + "': must be positive");
  return b;
}

}  // namespace texmesh::cli
