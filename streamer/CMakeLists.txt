# The runtime: level choice, the harmonic time-compensation scheduler, transports, client assembly.
add_library(texmesh_streamer
  src/bandwidth_trace.cpp
  src/bundle_fetch.cpp
  src/core_prefix.cpp
  src/experiments.cpp
  src/file_transports.cpp
  src/http_transport.cpp
  src/level_choice.cpp
  src/level_export.cpp
  src/output_texture.cpp
  src/rate_distortion_scheduler.cpp
  src/recorded_tiles.cpp
  src/simulation.cpp
  src/stream_report.cpp
  src/stream_session.cpp
  src/streaming_bundle_file.cpp
  src/texture_canvas.cpp
  src/texture_transfer.cpp
  src/progressive_transfer.cpp
  src/tile_fetcher.cpp
  src/tile_plan.cpp
  src/tile_scheduler.cpp
  src/transfer_outcome.cpp
)
add_library(texmesh::streamer ALIAS texmesh_streamer)
texmesh_target_defaults(texmesh_streamer)
target_include_directories(texmesh_streamer PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE src)
set_target_properties(texmesh_streamer PROPERTIES EXPORT_NAME streamer)
target_link_libraries(texmesh_streamer PUBLIC texmesh::gltf_ext PRIVATE CURL::libcurl)

if(TEXMESH_BUILD_TESTS)
  texmesh_unit_test(streamer_tests SOURCES test/scheduler_test.cpp test/rate_distortion_scheduler_test.cpp test/bandwidth_trace_test.cpp test/level_choice_test.cpp test/link_model_test.cpp
    test/texture_canvas_test.cpp test/bundle_fetch_test.cpp
    test/recorded_tiles_test.cpp LIBS texmesh::streamer)
  target_include_directories(streamer_tests PRIVATE src)
endif()

if(TEXMESH_FUZZ)
  foreach(fuzzer bundle_reader_fuzz stream_response_fuzz)
    add_executable(${fuzzer} fuzz/${fuzzer}.cpp)
    texmesh_target_defaults(${fuzzer})
    target_link_libraries(${fuzzer} PRIVATE texmesh::streamer)
    target_link_options(${fuzzer} PRIVATE -fsanitize=fuzzer)
  endforeach()
endif()
