#include "texmesh/gltf_container.h"

#include <gtest/gtest.h>

#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <fstream>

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

// --- The readers' bounds (texmesh/reader_limits.h), checked on what a file declares ---

TEST(ReaderLimits, JsonLongerThanAReaderTakesIsRefusedBeforeParsing) {
  const std::string json = R"({"asset":{"version":"2.0"}})" + std::string(kMaxJsonBytes, ' ');
  EXPECT_NE(message_of([&] { split_gltf_container(bytes_of(json), "x.gltf"); }).find("more than a reader takes (64 MiB)"), std::string::npos);
  EXPECT_NE(message_of([&] { split_gltf_container(glb_of(json), "x.glb"); }).find("more than a reader takes"), std::string::npos);
  EXPECT_NO_THROW(split_gltf_container(bytes_of(json.substr(0, kMaxJsonBytes)), "x.gltf"));
}

TEST(ReaderLimits, DeclaredBuffersAreHeldToTheBudgetTogether) {
  auto doc_with = [](const std::string& lengths) { return nlohmann::json::parse(R"({"buffers":[)" + lengths + "]}"); };
  EXPECT_NO_THROW(check_declared_buffer_bytes(doc_with(R"({"byteLength":2147483648},{"byteLength":2147483648})"), "x.gltf"));
  EXPECT_EQ(message_of([&] { check_declared_buffer_bytes(doc_with(R"({"byteLength":2147483648},{"byteLength":2147483649})"), "x.gltf"); }),
            "x.gltf: /buffers/1/byteLength: the buffers declare more than a reader holds (4 GiB in all)");
  EXPECT_NE(message_of([&] { check_declared_buffer_bytes(doc_with(R"({"byteLength":18446744073709551615})"), "x.gltf"); }).find("more than a reader holds"),
            std::string::npos);
  EXPECT_NE(message_of([&] { check_declared_buffer_bytes(doc_with(R"({"byteLength":-1})"), "x.gltf"); }).find("non-negative integer"), std::string::npos);
  EXPECT_NE(message_of([&] { check_declared_buffer_bytes(doc_with(R"({"byteLength":1.5})"), "x.gltf"); }).find("non-negative integer"), std::string::npos);
}

TEST(ReaderLimits, ABufferIsReadOnlyAsFarAsItsByteLength) {
  const auto folder = std::filesystem::temp_directory_path() / ("texmesh-limits-" + std::to_string(::getpid()));
  std::filesystem::create_directories(folder);
  { std::ofstream(folder / "x.bin", std::ios::binary).put('\x2a'); }
  std::filesystem::resize_file(folder / "x.bin", std::uintmax_t(5) << 30);  // sparse: 5 GiB, no disk
  auto core = [&](std::uint64_t length) {
    std::ofstream(folder / "x.gltf") << R"({"asset":{"version":"2.0"},"buffers":[{"uri":"x.bin","byteLength":)" << length << "}]}";
    return folder / "x.gltf";
  };
  const tinygltf::Model m = load_gltf(core(100));
  ASSERT_EQ(m.buffers.size(), 1u);
  EXPECT_EQ(m.buffers[0].data.size(), 100u) << "the declared bytes, not the file";
  EXPECT_EQ(m.buffers[0].data[0], 0x2a);
  EXPECT_NE(message_of([&] { load_gltf(core(std::uint64_t(5) << 30)); }).find("more than a reader holds"), std::string::npos)
      << "a buffer beyond the budget is refused from its declaration, never read";
  std::filesystem::resize_file(folder / "x.bin", 50);
  EXPECT_NE(message_of([&] { load_gltf(core(100)); }).find("50 bytes, but its buffer declares 100"), std::string::npos);
  std::filesystem::remove_all(folder);
}

}  // namespace
}  // namespace texmesh

namespace texmesh {
namespace {

// gltfpack -c writes a buffer with no uri that only stands in for EXT_meshopt_compression data; tinygltf
// refuses such a buffer in a .gltf, the reader loads it with no bytes for a decoder to fill.
TEST(MeshoptFallbackBuffers, LoadEmptyAndAMalformedMarkIsAnInputError) {
  const std::string head = R"({"asset":{"version":"2.0"},"buffers":[{"byteLength":64,"extensions":{"EXT_meshopt_compression":{"fallback":)";
  const tinygltf::Model m = load_gltf_bytes(bytes_of(head + "true}}}]}"), ".", nullptr, "fallback.gltf");
  ASSERT_EQ(m.buffers.size(), 1u);
  EXPECT_TRUE(m.buffers[0].data.empty());
  EXPECT_TRUE(m.buffers[0].uri.empty());
  // Not a boolean: not a stand-in, so tinygltf's own refusal of a uri-less buffer, as a UserError.
  EXPECT_THROW(load_gltf_bytes(bytes_of(head + "\"yes\"}}}]}"), ".", nullptr, "fallback.gltf"), UserError);
}

}  // namespace
}  // namespace texmesh
