// Checks JSON against the extension's schemas: the subset of JSON Schema draft 2020-12 those files use
// (type, properties, required, additionalProperties, items, min/maxItems, minProperties, minimum,
// maximum, exclusiveMinimum, multipleOf, minLength, anyOf, dependentRequired, $ref to a sibling file). A keyword outside the
// subset is a bug in the schema files, reported as such by the unit test that loads them all.
#pragma once

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace texmesh {

struct SchemaViolation {
  std::string pointer;  // JSON pointer into the checked document
  std::string message;
};

// `schema_name` is a file of spec/schema, e.g. "glTF.TEXMESH_adaptive_streaming.schema.json"; `pointer`
// is where `value` sits in the whole document (prefix of every reported pointer).
std::vector<SchemaViolation> check_schema(const nlohmann::json& value, const std::string& schema_name, const std::string& pointer);

// Keywords of a schema file that the checker does not implement (empty when all are understood).
std::vector<std::string> unsupported_schema_keywords(const std::string& schema_name);

}  // namespace texmesh
