add_executable(texmesh-gltf main.cpp terminal_progress.cpp cmd_convert.cpp cmd_inspect.cpp cmd_extract.cpp cmd_simulate.cpp cmd_stream.cpp cmd_validate.cpp atomic_output.cpp units.cpp)
texmesh_target_defaults(texmesh-gltf)
target_link_libraries(texmesh-gltf PRIVATE texmesh::converter texmesh::streamer texmesh::gltf_ext CLI11::CLI11)
texmesh_tinygltf_first(texmesh-gltf)
