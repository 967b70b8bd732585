// validate on hostile input: every malformed document gives an error or a violation, never a crash, a
// hang or an out-of-bounds read (this suite runs under ASan+UBSan in CI).
#include "texmesh/bundle_validation.h"

#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <string>

#include "texmesh/user_error.h"

namespace texmesh {
namespace {

const std::string kExt = "/extensions/TEXMESH_adaptive_streaming";

std::vector<std::uint8_t> bytes(const std::string& s) { return {s.begin(), s.end()}; }

ValidationResult validate_text(const std::string& json) {
  return validate_bundle_bytes(bytes(json), "test.gltf", std::filesystem::temp_directory_path() / "texmesh-no-such-folder");
}

bool has(const ValidationResult& r, int rule, const std::string& pointer, const std::string& part) {
  for (const Violation& v : r.violations)
    if (v.rule == rule && v.pointer == pointer && v.message.find(part) != std::string::npos) return true;
  return false;
}

std::string dump(const ValidationResult& r) {
  std::string s;
  for (const Violation& v : r.violations) s += "\n  rule " + std::to_string(v.rule) + " " + v.pointer + ": " + v.message;
  return s;
}

// A minimal extension whose only flaws are those a test puts in.
std::string with_extension(const std::string& ext_members, const std::string& root_members = "") {
  return R"({"asset":{"version":"2.0"},"extensionsUsed":["TEXMESH_adaptive_streaming"],)" + root_members +
         R"("extensions":{"TEXMESH_adaptive_streaming":{"version":1,"mesh":0,"fallbackLevel":0,)" + ext_members + "}}}";
}

const std::string kLevel =
    R"({"scale":0,"sigma":0,"vertexCount":3,"triangleCount":1,"featurePointCount":0,"geometricError":{"max":0,"rms":0},"vertices":{"POSITION":0},"primitives":[{"material":0,"indices":1}]})";

TEST(ValidateHostile, UnreadableDocumentsAreErrors) {
  EXPECT_THROW(validate_text(""), UserError);
  EXPECT_THROW(validate_text(R"({"asset": {"version": "2.0"}, "extensions": {)"), UserError);  // truncated
  EXPECT_THROW(validate_text(std::string(100000, '[')), UserError);                            // deep nesting
  EXPECT_THROW(validate_text(std::string(300, '{')), UserError);
  EXPECT_THROW(validate_text("\xff\xfe garbage"), UserError);
}

TEST(ValidateHostile, NestingInsideStringsIsNotNesting) {
  const ValidationResult r = validate_text(R"({"asset":{"version":"2.0","generator":")" + std::string(1000, '[') + R"("}})");
  EXPECT_TRUE(has(r, 1, kExt, "missing")) << dump(r);
}

TEST(ValidateHostile, BrokenGlbContainersAreErrors) {
  std::vector<std::uint8_t> glb(20, 0);
  std::memcpy(glb.data(), "glTF", 4);
  EXPECT_THROW(validate_bundle_bytes(glb, "x.glb", "."), UserError);  // version 0
  glb[4] = 2;
  glb[8] = 20;
  glb[12] = 0xff, glb[13] = 0xff, glb[14] = 0xff, glb[15] = 0x7f;  // JSON chunk of 2 GB
  std::memcpy(glb.data() + 16, "JSON", 4);
  EXPECT_THROW(validate_bundle_bytes(glb, "x.glb", "."), UserError);
  std::vector<std::uint8_t> shorter(glb.begin(), glb.begin() + 10);
  EXPECT_THROW(validate_bundle_bytes(shorter, "x.glb", "."), UserError);
}

TEST(ValidateHostile, WrongTypesAreSchemaViolations) {
  const ValidationResult r = validate_text(with_extension(R"("levels":"many","textures":{"a":1})"));
  EXPECT_TRUE(has(r, 1, kExt + "/levels", "must be an array")) << dump(r);
  EXPECT_TRUE(has(r, 1, kExt + "/textures", "must be an array")) << dump(r);
  const ValidationResult n = validate_text(R"({"asset":{"version":"2.0"},"extensions":{"TEXMESH_adaptive_streaming":null}})");
  EXPECT_TRUE(has(n, 1, kExt, "must be an object")) << dump(n);
  EXPECT_TRUE(has(validate_text("[1,2]"), 1, "", "must be a JSON object"));
}

TEST(ValidateHostile, HugeArraysAreBoundedAndRejected) {
  std::string levels = "[";
  for (int i = 0; i < 100000; ++i) levels += std::string(i ? "," : "") + R"({"scale":"x"})";
  levels += "]";
  const ValidationResult r = validate_text(with_extension(R"("levels":)" + levels));
  EXPECT_TRUE(has(r, 1, kExt + "/levels", "at most 64 items")) << dump(r).substr(0, 500);
  EXPECT_LE(r.violations.size(), 1001u);  // reports are capped, not one per element
}

TEST(ValidateHostile, OutOfRangeNumbersNeverOverflow) {
  const std::string huge = "18446744073709551615";  // 2^64 - 1
  const ValidationResult r = validate_text(with_extension(R"("levels":[)" + kLevel + "]",
                                                          R"("buffers":[{"byteLength":)" + huge + R"(,"uri":"a.bin"}],)"
                                                          R"("bufferViews":[{"buffer":0,"byteOffset":)" + huge + R"(,"byteLength":)" + huge + R"(}],)"
                                                          R"("accessors":[{"bufferView":0,"componentType":5126,"type":"VEC3","count":)" + huge + R"(},)"
                                                          R"({"bufferView":0,"componentType":5125,"type":"SCALAR","count":3,"byteOffset":1e300}],)"
                                                          R"("meshes":[{"primitives":[{"attributes":{"POSITION":0},"indices":1}]}],)"));
  EXPECT_TRUE(has(r, 11, "/buffers/0/uri", "does not exist")) << dump(r);
  EXPECT_TRUE(has(r, 11, "/bufferViews/0", "lie outside buffer 0")) << dump(r);
  EXPECT_TRUE(has(r, 11, "/accessors/1", "must be valid")) << dump(r);
  EXPECT_TRUE(has(r, 11, "/buffers", "more than a reader holds")) << dump(r);
}

TEST(ValidateHostile, NegativeAndFractionalIndicesAreSchemaViolations) {
  const ValidationResult r = validate_text(with_extension(R"("levels":[)" + kLevel + R"(],"tables":-1,"textures":[])"));
  EXPECT_TRUE(has(r, 1, kExt + "/tables", "must be at least 0")) << dump(r);
  const ValidationResult f = validate_text(with_extension(R"("levels":[)" + std::string(kLevel).replace(kLevel.find("\"vertexCount\":3"), 15, "\"vertexCount\":3.5") + "]"));
  EXPECT_TRUE(has(f, 1, kExt + "/levels/0/vertexCount", "must be an integer")) << dump(f);
}

TEST(ValidateHostile, ReferencesPastTheArraysAreViolations) {
  // Schema-valid, but the level names accessors and a mesh the asset does not have.
  const ValidationResult r = validate_text(with_extension(R"("levels":[)" + kLevel + "]"));
  EXPECT_TRUE(has(r, 2, kExt + "/mesh", "does not exist")) << dump(r);
  EXPECT_TRUE(has(r, 4, kExt + "/levels/0/vertices/POSITION", "does not exist")) << dump(r);
  EXPECT_TRUE(has(r, 5, kExt + "/levels/0/primitives/0/indices", "does not exist")) << dump(r);
}

TEST(ValidateHostile, UrisThatLeaveTheBundleAreRefusedBeforeAnyFileIsOpened) {
  for (const char* uri : {"../x.bin", "/etc/passwd", "file:///etc/passwd", "a/../../x.bin", "%2E%2E/x.bin", "a\\\\..\\\\x.bin"}) {
    const ValidationResult r = validate_text(with_extension(R"("levels":[)" + kLevel + "]", std::string(R"("buffers":[{"byteLength":4,"uri":")") + uri + R"("}],)"));
    EXPECT_TRUE(!r.violations.empty() && r.violations.front().rule == 11 && r.violations.front().pointer == "/buffers/0/uri") << uri << dump(r);
  }
}

}  // namespace
}  // namespace texmesh
