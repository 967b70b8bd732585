# A program outside the texmesh build, configured against an installed texmesh (find_package) as another
# project would be: it must compile against the installed headers and link with the exported targets only.
cmake_minimum_required(VERSION 3.25)
project(texmesh_consumer LANGUAGES CXX)
find_package(texmesh 0.1 REQUIRED)
add_executable(texmesh_consumer main.cpp)
target_compile_features(texmesh_consumer PRIVATE cxx_std_20)
target_compile_options(texmesh_consumer PRIVATE -Wall -Wextra -Werror)
target_link_libraries(texmesh_consumer PRIVATE texmesh::converter texmesh::streamer)
