# Benchmarks: never timed tests. `cmake --build build --target bench` runs them all (bench/run_all.sh).
find_package(tinyobjloader REQUIRED)

add_executable(bench_ingest ingest_bench.cpp)
texmesh_target_defaults(bench_ingest)
target_link_libraries(bench_ingest PRIVATE texmesh::converter tinyobjloader::tinyobjloader)

add_executable(bench_lod lod_bench.cpp ${PROJECT_SOURCE_DIR}/cli/conversion_heap.cpp)
texmesh_target_defaults(bench_lod)
target_link_libraries(bench_lod PRIVATE texmesh::converter)

add_executable(bench_tiles tiles_bench.cpp)
texmesh_target_defaults(bench_tiles)
target_link_libraries(bench_tiles PRIVATE texmesh::converter)
target_include_directories(bench_tiles PRIVATE ${PROJECT_SOURCE_DIR}/converter/src)

add_executable(bench_streamer streamer_bench.cpp)
texmesh_target_defaults(bench_streamer)
target_link_libraries(bench_streamer PRIVATE texmesh::streamer texmesh::converter)
target_include_directories(bench_streamer PRIVATE ${PROJECT_SOURCE_DIR}/streamer/src)

add_custom_target(bench
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_all.sh ${CMAKE_BINARY_DIR} ${PROJECT_SOURCE_DIR}/../shared/data
  DEPENDS bench_ingest bench_lod bench_tiles bench_streamer bench_resize bench_startup_trivial bench_startup_linked make_test_scan texmesh-gltf
  USES_TERMINAL)

# Start-up (bench/startup.py): a libc-only reference and the version line with the image stack linked.
add_executable(bench_startup_trivial startup_trivial.cpp)
target_link_options(bench_startup_trivial PRIVATE "LINKER:--as-needed" -static-libstdc++ -static-libgcc)
add_executable(bench_startup_linked startup_linked.cpp)
texmesh_target_defaults(bench_startup_linked)
target_link_libraries(bench_startup_linked PRIVATE texmesh::converter)

# Quality per byte in texture space over real traces (bench/texture_quality.cpp, docs/streaming.md).
add_executable(bench_texture_quality texture_quality.cpp)
texmesh_target_defaults(bench_texture_quality)
target_link_libraries(bench_texture_quality PRIVATE texmesh::streamer texmesh::converter)
target_include_directories(bench_texture_quality PRIVATE ${PROJECT_SOURCE_DIR}/converter/src)

# Progressive JPEG tiles against the baseline ladder (bench/progressive_tiles.cpp, docs/streaming.md).
add_executable(bench_progressive_tiles progressive_tiles.cpp)
texmesh_target_defaults(bench_progressive_tiles)
target_link_libraries(bench_progressive_tiles PRIVATE texmesh::streamer texmesh::converter libjpeg-turbo::jpeg)
target_include_directories(bench_progressive_tiles PRIVATE ${PROJECT_SOURCE_DIR}/converter/src)

# The core texture's reduction against OpenImageIO's Lanczos and a TurboJPEG decode (bench/resize_bench.cpp).
add_executable(bench_resize resize_bench.cpp)
texmesh_target_defaults(bench_resize)
target_link_libraries(bench_resize PRIVATE texmesh::converter PkgConfig::OIIO)

