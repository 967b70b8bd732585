# The extension's data model, its JSON through tinygltf values, its binary tables and its rules.
add_library(texmesh_gltf_ext
  src/accessor_data.cpp
  src/extension.cpp
  src/gltf_file.cpp
  src/image_header.cpp
  src/jpeg_codec.cpp
  src/inspect.cpp
  src/level_reader.cpp
  src/tile_addressing.cpp
  src/tile_tables.cpp
)
add_library(texmesh::gltf_ext ALIAS texmesh_gltf_ext)
texmesh_target_defaults(texmesh_gltf_ext)
target_include_directories(texmesh_gltf_ext PUBLIC include PRIVATE src)
target_link_libraries(texmesh_gltf_ext PUBLIC TinyGLTF::TinyGLTF nlohmann_json::nlohmann_json PRIVATE libjpeg-turbo::turbojpeg)

if(TEXMESH_BUILD_TESTS)
  texmesh_unit_test(gltf_ext_tests SOURCES test/image_header_test.cpp test/tile_addressing_test.cpp LIBS texmesh::gltf_ext)
endif()
