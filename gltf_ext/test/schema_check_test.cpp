#include "schema_check.h"

#include <gtest/gtest.h>

#include "schema_files.h"

namespace texmesh {
namespace {

TEST(SchemaFiles, EveryKeywordIsOneTheCheckerImplements) {
  ASSERT_GE(schema_files().size(), 4u);
  for (const SchemaFile& f : schema_files()) {
    const auto unknown = unsupported_schema_keywords(std::string(f.name));
    EXPECT_TRUE(unknown.empty()) << f.name << ": " << unknown.front();
    const auto doc = nlohmann::json::parse(f.text);
    EXPECT_EQ(doc.value("$schema", ""), "https://json-schema.org/draft/2020-12/schema") << f.name;
    EXPECT_EQ(doc.value("$id", ""), std::string(f.name));
  }
}

TEST(SchemaCheck, ReportsEachViolationWithItsPointer) {
  const auto level = nlohmann::json::parse(
      R"({"scale":0,"sigma":-1,"vertexCount":2,"triangleCount":1.5,"featurePointCount":0,"geometricError":{"max":0},"vertices":{},"primitives":[]})");
  const auto v = check_schema(level, "level.schema.json", "/L");
  auto has = [&](const std::string& ptr, const std::string& part) {
    for (const auto& x : v)
      if (x.pointer == ptr && x.message.find(part) != std::string::npos) return true;
    return false;
  };
  EXPECT_TRUE(has("/L/sigma", "at least 0"));
  EXPECT_TRUE(has("/L/vertexCount", "at least 3"));
  EXPECT_TRUE(has("/L/triangleCount", "must be an integer"));
  EXPECT_TRUE(has("/L/geometricError/rms", "required property is missing"));
  EXPECT_TRUE(has("/L/vertices", "must not be empty"));
  EXPECT_TRUE(has("/L/primitives", "at least 1 item"));
  EXPECT_EQ(v.size(), 6u);
}

TEST(SchemaCheck, IntegersMayBeWrittenAsWholeFloats) {
  const auto ok = nlohmann::json::parse(R"({"first":-1,"step":0.02,"count":151.0,"totalSizes":3,"qualities":4})");
  nlohmann::json scale = nlohmann::json::parse(
      R"({"defaultQuality":80,"qualityRange":[40,100],"deltaQ":60,"meanEta":0.3,"featurePoints":5,"featureCounts":2})");
  scale["gamma"] = ok;
  EXPECT_TRUE(check_schema(scale, "tileScale.schema.json", "").empty());
  scale["gamma"]["step"] = 0;
  const auto v = check_schema(scale, "tileScale.schema.json", "");
  ASSERT_EQ(v.size(), 1u);
  EXPECT_EQ(v[0].pointer, "/gamma/step");
  EXPECT_EQ(v[0].message, "must be greater than 0");
}

TEST(SchemaCheck, EscapesPointerTokens) {
  const auto level = nlohmann::json::parse(
      R"({"scale":0,"sigma":0,"vertexCount":3,"triangleCount":1,"featurePointCount":0,"geometricError":{"max":0,"rms":0},"vertices":{"a/b~c":-1},"primitives":[{"material":0,"indices":0}]})");
  const auto v = check_schema(level, "level.schema.json", "");
  ASSERT_EQ(v.size(), 1u);
  EXPECT_EQ(v[0].pointer, "/vertices/a~1b~0c");
}

}  // namespace
}  // namespace texmesh
