# Benchmarks: never timed tests. `cmake --build build --target bench` runs them all (bench/run_all.sh).
find_package(tinyobjloader REQUIRED)

add_executable(bench_ingest ingest_bench.cpp)
texmesh_target_defaults(bench_ingest)
texmesh_tinygltf_first(bench_ingest)
target_link_libraries(bench_ingest PRIVATE texmesh::converter tinyobjloader::tinyobjloader)

add_executable(bench_lod lod_bench.cpp)
texmesh_target_defaults(bench_lod)
texmesh_tinygltf_first(bench_lod)
target_link_libraries(bench_lod PRIVATE texmesh::converter)

add_custom_target(bench
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_all.sh ${CMAKE_BINARY_DIR} ${PROJECT_SOURCE_DIR}/../shared/data
  DEPENDS bench_ingest bench_lod make_test_scan texmesh-gltf
  USES_TERMINAL)
