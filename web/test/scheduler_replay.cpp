// The native half of the WebAssembly check (web/test/wasm_agrees.mjs): replays a log the browser build
// wrote (its level, policy, T0, beta0 and, step by step, the elapsed time it asked at and how long each tile
// took) through the same C interface compiled natively, and prints the decisions it makes, one JSON per line.
// Usage: scheduler_replay CORE.gltf LOG.json
#include <cstdio>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

extern "C" {
const char* tm_last_error();
int tm_open(const std::uint8_t* bytes, std::size_t length, const char* name);
const char* tm_table_ranges(int handle, int level, int rate_distortion, int progressive);
int tm_set_tables(int handle, const std::uint8_t* bytes, std::size_t length);
int tm_start(int handle, int level, const char* policy, double T0, double beta0);
const char* tm_next(int handle, double elapsed);
int tm_completed(int handle, double actual);
int tm_failed(int handle, double spent, const char* reason);
const char* tm_report(int handle, double T0);
}

namespace {
std::vector<std::uint8_t> read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + path);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

int fail(const std::string& why) {
  std::fprintf(stderr, "scheduler_replay: %s\n", why.c_str());
  return 2;
}
}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) return fail("usage: scheduler_replay CORE.gltf LOG.json");
  try {
    const std::string core_path = argv[1];
    const auto core = read_file(core_path);
    const nlohmann::json log = nlohmann::json::parse(read_file(argv[2]));
    const int h = tm_open(core.data(), core.size(), core_path.c_str());
    if (!h) return fail(tm_last_error());
    const int level = log.at("level").get<int>();
    const bool rd = log.at("policy").get<std::string>() == "rd";
    const nlohmann::json ranges = nlohmann::json::parse(tm_table_ranges(h, level, rd ? 1 : 0, 0));
    const std::string dir = core_path.substr(0, core_path.find_last_of('/') + 1);
    const auto whole = read_file(dir + ranges.at("uri").get<std::string>());
    std::vector<std::uint8_t> tables(ranges.at("byteLength").get<std::size_t>(), 0);
    for (const auto& r : ranges.at("ranges")) {
      const auto offset = r[0].get<std::size_t>(), length = r[1].get<std::size_t>();
      std::copy(whole.begin() + std::ptrdiff_t(offset), whole.begin() + std::ptrdiff_t(offset + length), tables.begin() + std::ptrdiff_t(offset));
    }
    if (!tm_set_tables(h, tables.data(), tables.size())) return fail(tm_last_error());
    const double T0 = log.at("T0").get<double>();
    if (tm_start(h, level, log.at("policy").get<std::string>().c_str(), T0, log.at("beta0").get<double>()) < 0) return fail(tm_last_error());
    for (const auto& step : log.at("steps")) {
      const std::string decision = tm_next(h, step.at("elapsed").get<double>());
      std::printf("%s\n", decision.c_str());
      if (decision == "null") break;
      const int ok = step.contains("failed") ? tm_failed(h, step.at("actual").get<double>(), step.at("failed").get<std::string>().c_str())
                                             : tm_completed(h, step.at("actual").get<double>());
      if (!ok) return fail(tm_last_error());
    }
    std::printf("%s\n", tm_report(h, T0));
  } catch (const std::exception& e) {
    return fail(e.what());
  }
  return 0;
}
