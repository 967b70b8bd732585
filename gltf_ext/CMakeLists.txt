# The extension's data model, its JSON through tinygltf values, its binary tables and its rules.
add_library(texmesh_gltf_ext
  src/accessor_data.cpp
  src/bundle_rules.cpp
  src/progressive_rules.cpp
  src/progressive_tile.cpp
  src/bundle_uri.cpp
  src/durable_write.cpp
  src/gltf_container.cpp
  src/bundle_validation.cpp
  src/extension.cpp
  src/gltf_file.cpp
  src/image_header.cpp
  src/image_scale.cpp
  src/jpeg_codec.cpp
  src/inspect.cpp
  src/level_reader.cpp
  src/meshopt_copy.cpp
  src/schema_check.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/schema_files.cpp
  src/tile_addressing.cpp
  src/rate_distortion.cpp
  src/tile_tables.cpp
  src/uv_coverage.cpp
  src/version.cpp
)
# The spec's schema files, compiled in: `validate` checks against exactly what the spec publishes.
file(GLOB TEXMESH_SCHEMA_FILES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/spec/schema/*.schema.json)
add_custom_command(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/schema_files.cpp
  COMMAND ${CMAKE_COMMAND} -DSCHEMA_DIR=${PROJECT_SOURCE_DIR}/spec/schema -DOUTPUT=${CMAKE_CURRENT_BINARY_DIR}/schema_files.cpp
          -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_schemas.cmake
  DEPENDS ${TEXMESH_SCHEMA_FILES} ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_schemas.cmake
  COMMENT "Embedding spec/schema")
add_library(texmesh::gltf_ext ALIAS texmesh_gltf_ext)
texmesh_target_defaults(texmesh_gltf_ext)
target_include_directories(texmesh_gltf_ext PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE src)
set_target_properties(texmesh_gltf_ext PROPERTIES EXPORT_NAME gltf_ext)
target_compile_definitions(texmesh_gltf_ext PRIVATE TEXMESH_VERSION="${PROJECT_VERSION}")
target_link_libraries(texmesh_gltf_ext PUBLIC TinyGLTF::TinyGLTF nlohmann_json::nlohmann_json PRIVATE libjpeg-turbo::turbojpeg meshoptimizer::meshoptimizer Threads::Threads)
# Debian's libdraco.so carries its own, differently built copy of tinygltf and exports its symbols: whatever
# links texmesh (our executables, and a consumer of the installed package) loads libtinygltf.so first, so
# that every tinygltf call binds there (tests check it). An interface option, so it travels with the target.
target_link_options(texmesh_gltf_ext INTERFACE "LINKER:--push-state,--no-as-needed" -ltinygltf "LINKER:--pop-state")

if(TEXMESH_BUILD_TESTS)
  texmesh_unit_test(gltf_ext_tests SOURCES test/image_header_test.cpp test/gltf_container_test.cpp test/durable_write_test.cpp test/tile_addressing_test.cpp test/schema_check_test.cpp
    test/bundle_validation_test.cpp test/bundle_uri_test.cpp LIBS texmesh::gltf_ext)
  target_include_directories(gltf_ext_tests PRIVATE src)
endif()

if(TEXMESH_FUZZ)
  add_executable(validate_fuzz fuzz/validate_fuzz.cpp)
  texmesh_target_defaults(validate_fuzz)
  target_link_libraries(validate_fuzz PRIVATE texmesh::gltf_ext)
  target_link_options(validate_fuzz PRIVATE -fsanitize=fuzzer)
endif()
