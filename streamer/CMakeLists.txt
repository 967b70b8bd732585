# The runtime: level choice, the harmonic time-compensation scheduler, transports, client assembly.
add_library(texmesh_streamer
  src/level_export.cpp
)
add_library(texmesh::streamer ALIAS texmesh_streamer)
texmesh_target_defaults(texmesh_streamer)
target_include_directories(texmesh_streamer PUBLIC include PRIVATE src)
target_link_libraries(texmesh_streamer PUBLIC texmesh::gltf_ext)
