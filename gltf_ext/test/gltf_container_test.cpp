#include "texmesh/gltf_container.h"

#include <gtest/gtest.h>

#include <cstring>

#include "texmesh/gltf_file.h"
#include "texmesh/user_error.h"

namespace texmesh {
namespace {

std::vector<std::uint8_t> bytes_of(const std::string& s) { return {s.begin(), s.end()}; }

// A GLB of `json` and, when given, a BIN chunk of `bin` bytes.
std::vector<std::uint8_t> glb_of(std::string json, std::size_t bin = 0) {
  while (json.size() % 4) json.push_back(' ');
  std::vector<std::uint8_t> out(20 + json.size() + (bin ? 8 + bin : 0), 0);
  auto put = [&](std::size_t at, std::uint32_t v) { std::memcpy(out.data() + at, &v, 4); };
  std::memcpy(out.data(), "glTF", 4);
  put(4, 2);
  put(8, std::uint32_t(out.size()));
  put(12, std::uint32_t(json.size()));
  put(16, 0x4E4F534A);
  std::memcpy(out.data() + 20, json.data(), json.size());
  if (bin) {
    put(20 + json.size(), std::uint32_t(bin));
    put(24 + json.size(), 0x004E4942);
  }
  return out;
}

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const UserError& e) {
    return e.what();
  }
  return "";
}

TEST(GltfContainer, SplitsAGlbIntoItsJsonAndBinChunks) {
  const GltfContainer c = split_gltf_container(glb_of(R"({"asset":{"version":"2.0"}})", 8), "a.glb");
  EXPECT_TRUE(c.glb);
  EXPECT_EQ(c.jsonText.substr(0, 27), R"({"asset":{"version":"2.0"}})");
  EXPECT_TRUE(c.hasBin);
  EXPECT_EQ(c.binLength, 8u);
  EXPECT_EQ(c.binOffset, 20 + 28 + 8u);
  const GltfContainer t = split_gltf_container(bytes_of("{}"), "a.gltf");
  EXPECT_FALSE(t.glb);
  EXPECT_EQ(t.jsonText, "{}");
}

TEST(GltfContainer, RefusesBrokenGlbHeadersAndChunks) {
  auto glb = glb_of("{}", 8);
  auto broken = [&](auto&& change) {
    auto copy = glb;
    change(copy);
    return message_of([&] { split_gltf_container(copy, "a.glb"); });
  };
  EXPECT_NE(broken([](auto& b) { b[4] = 1; }).find("version 1"), std::string::npos);
  EXPECT_NE(broken([](auto& b) { b[8] += 4; }).find("header says"), std::string::npos);
  EXPECT_NE(broken([](auto& b) { b[16] = 'X'; }).find("first chunk is not JSON"), std::string::npos);
  EXPECT_NE(broken([](auto& b) { b[12] = 0xf0; }).find("JSON chunk runs past"), std::string::npos);
  EXPECT_NE(broken([](auto& b) { b[24 + 4] = 'X'; }).find("second chunk is not BIN"), std::string::npos);
  EXPECT_NE(broken([](auto& b) { b[20 + 4] = 0x40; }).find("BIN chunk runs past"), std::string::npos);
  EXPECT_NE(broken([](auto& b) { b.resize(12); }).find("shorter than its header"), std::string::npos);
}

TEST(GltfContainer, JsonDepthIsBoundedAndStringsDoNotCount) {
  const std::string deep = std::string(kMaxJsonDepth + 1, '[') + std::string(kMaxJsonDepth + 1, ']');
  EXPECT_NE(message_of([&] { check_json_depth(deep, "x.gltf"); }).find("nested deeper than 256"), std::string::npos);
  EXPECT_NO_THROW(check_json_depth(std::string(kMaxJsonDepth, '[') + std::string(kMaxJsonDepth, ']'), "x.gltf"));
  EXPECT_NO_THROW(check_json_depth(R"({"a":")" + std::string(5000, '[') + R"(\"["})", "x.gltf"));
  EXPECT_NE(message_of([&] { parse_gltf_json("{\"a\": [1,", "x.gltf"); }).find("not valid JSON (at byte"), std::string::npos);
}

// The readers of inspect and extract (tinygltf) get a UserError, not a stack overflow, from 20,000 nested
// arrays in `extras`, in a .gltf and in a GLB alike.
TEST(GltfContainer, TinygltfNeverSeesDeeplyNestedJson) {
  const std::string json = R"({"asset":{"version":"2.0"},"extras":)" + std::string(20000, '[') + std::string(20000, ']') + "}";
  EXPECT_NE(message_of([&] { load_gltf_bytes(bytes_of(json), ".", nullptr, "x.gltf"); }).find("nested deeper"), std::string::npos);
  EXPECT_NE(message_of([&] { load_gltf_bytes(glb_of(json), ".", nullptr, "x.glb"); }).find("nested deeper"), std::string::npos);
}

}  // namespace
}  // namespace texmesh
