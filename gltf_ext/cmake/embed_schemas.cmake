# Writes a C++ source that holds every spec/schema/*.json file's text, so `validate` checks bundles
# against the very files the spec publishes. Run at build time with -DSCHEMA_DIR= -DOUTPUT=.
file(GLOB schemas "${SCHEMA_DIR}/*.schema.json")
list(SORT schemas)
set(body "// Generated from spec/schema by gltf_ext/cmake/embed_schemas.cmake: do not edit.\n#include \"schema_files.h\"\n\nnamespace texmesh {\n\nconst std::vector<SchemaFile>& schema_files() {\n  static const std::vector<SchemaFile> files = {\n")
foreach(schema IN LISTS schemas)
  get_filename_component(name "${schema}" NAME)
  file(READ "${schema}" text)
  string(APPEND body "      {\"${name}\", R\"texmesh_schema(${text})texmesh_schema\"},\n")
endforeach()
string(APPEND body "  };\n  return files;\n}\n\n}  // namespace texmesh\n")
file(WRITE "${OUTPUT}.tmp" "${body}")
file(COPY_FILE "${OUTPUT}.tmp" "${OUTPUT}" ONLY_IF_DIFFERENT)
