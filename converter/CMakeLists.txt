# From a textured scan to a glTF bundle: ingestion, analysis, levels, tiles, writing. The core reads JPEG
# and PNG textures itself; the other formats come from OpenImageIO through two functions
# (src/other_image_formats.h) that texmesh::converter links in (texmesh_image_formats) and the CLI loads
# from a module (cli/images_module.h).
add_library(texmesh_converter_core STATIC
  src/convert.cpp
  src/convert_options.cpp
  src/core_model.cpp
  src/material_maps.cpp
  src/decimation.cpp
  src/draco_core.cpp
  src/feature_stats.cpp
  src/jpeg_ladder.cpp
  src/progressive_strip.cpp
  src/progressive_stream.cpp
  src/level_writer.cpp
  src/lod.cpp
  src/scale_space.cpp
  src/scale_space_1d.cpp
  src/surface_distance.cpp
  src/triangle_bvh.cpp
  src/level_queue.cpp
  src/surface_topology.cpp
  src/texture_tiles.cpp
  src/tile_grid.cpp
  src/tile_previews.cpp
  src/gltf_builder.cpp
  src/gltf_compression.cpp
  src/gltf_reader.cpp
  src/gltf_scene.cpp
  src/image_io.cpp
  src/png_file.cpp
  src/area_reduce.cpp
  src/cubic_passes.cpp
  src/cubic_reduce.cpp
  src/mesh_builder.cpp
  src/mtl_parser.cpp
  src/obj_parser.cpp
  src/obj_reader.cpp
  src/ply_parser.cpp
  src/ply_reader.cpp
  src/rate_distortion_tables.cpp
  src/scan_paths.cpp
  src/scan_reader.cpp
  src/staged_directory.cpp
  src/text_decoding.cpp
  src/triangulate.cpp
  src/weighted_error.cpp
)
texmesh_target_defaults(texmesh_converter_core)
# Loops the compiler should vectorise, which GCC's -O2 cost model leaves scalar (-O3 makes each about twice
# as fast): the distortion of every tile at every quality, and the texture's reductions.
set_source_files_properties(src/weighted_error.cpp src/cubic_passes.cpp src/cubic_reduce.cpp src/area_reduce.cpp PROPERTIES COMPILE_OPTIONS -O3)
target_include_directories(texmesh_converter_core PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE src)
set_target_properties(texmesh_converter_core PROPERTIES EXPORT_NAME converter_core)
target_link_libraries(texmesh_converter_core
  PUBLIC texmesh::gltf_ext
  PRIVATE PNG::PNG libjpeg-turbo::turbojpeg libjpeg-turbo::jpeg meshoptimizer::meshoptimizer draco::draco Threads::Threads)

add_library(texmesh_image_formats STATIC src/other_images_oiio.cpp)
texmesh_target_defaults(texmesh_image_formats)
target_include_directories(texmesh_image_formats PRIVATE src ${CMAKE_CURRENT_SOURCE_DIR}/include)
set_target_properties(texmesh_image_formats PROPERTIES EXPORT_NAME converter_image_formats)
target_link_libraries(texmesh_image_formats PUBLIC texmesh::gltf_ext PRIVATE PkgConfig::OIIO)

add_library(texmesh_converter INTERFACE)
add_library(texmesh::converter ALIAS texmesh_converter)
set_target_properties(texmesh_converter PROPERTIES EXPORT_NAME converter)
target_link_libraries(texmesh_converter INTERFACE texmesh_converter_core texmesh_image_formats)

if(TEXMESH_BUILD_TESTS)
  texmesh_unit_test(converter_tests
    SOURCES test/obj_parser_test.cpp test/triangulate_test.cpp test/mesh_builder_test.cpp test/obj_reader_test.cpp
            test/staged_directory_test.cpp test/text_decoding_test.cpp test/mtl_parser_test.cpp
            test/scale_space_test.cpp test/decimation_test.cpp test/tiling_test.cpp test/rate_distortion_test.cpp test/gltf_reader_test.cpp test/ply_reader_test.cpp test/convert_options_test.cpp
            test/area_reduce_test.cpp test/surface_distance_test.cpp test/triangle_bvh_test.cpp test/worker_limit_test.cpp test/radix_sort_test.cpp test/surface_topology_test.cpp test/work_crew_test.cpp
            test/progressive_strip_test.cpp test/progressive_stream_test.cpp test/weighted_error_test.cpp test/texel_runs_test.cpp
    LIBS texmesh::converter libjpeg-turbo::jpeg)
  target_include_directories(converter_tests PRIVATE src)
endif()

if(TEXMESH_FUZZ)
  add_executable(obj_mtl_fuzz fuzz/obj_mtl_fuzz.cpp)
  texmesh_target_defaults(obj_mtl_fuzz)
  target_include_directories(obj_mtl_fuzz PRIVATE src)
  target_link_libraries(obj_mtl_fuzz PRIVATE texmesh::converter)
  target_link_options(obj_mtl_fuzz PRIVATE -fsanitize=fuzzer)
  add_executable(ply_fuzz fuzz/ply_fuzz.cpp)
  texmesh_target_defaults(ply_fuzz)
  target_include_directories(ply_fuzz PRIVATE src)
  target_link_libraries(ply_fuzz PRIVATE texmesh::converter)
  target_link_options(ply_fuzz PRIVATE -fsanitize=fuzzer)
  add_executable(gltf_scan_fuzz fuzz/gltf_scan_fuzz.cpp)
  texmesh_target_defaults(gltf_scan_fuzz)
  target_link_libraries(gltf_scan_fuzz PRIVATE texmesh::converter)
  target_link_options(gltf_scan_fuzz PRIVATE -fsanitize=fuzzer)
endif()
