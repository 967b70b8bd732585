// The extension's JSON schemas (spec/schema/*.schema.json), compiled in.
#pragma once

#include <string_view>
#include <vector>

namespace texmesh {

struct SchemaFile {
  std::string_view name;  // e.g. "level.schema.json", as $ref names it
  std::string_view text;
};

const std::vector<SchemaFile>& schema_files();

}  // namespace texmesh
