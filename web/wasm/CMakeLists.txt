# The browser runtime's scheduler as WebAssembly, from the CLI's own sources (web/wasm/scheduler_api.cpp).
# Configure with Debian's emscripten:  emcmake cmake -S web/wasm -B build/wasm && cmake --build build/wasm
# Loads in a page or a worker; Node.js callers pass {wasmBinary} (web/test/*.mjs do). (The native build's -DTEXMESH_WASM=ON target `texmesh_wasm` does both). Writes web/dist/texmesh_scheduler.mjs
# and its .wasm beside it.
cmake_minimum_required(VERSION 3.25)
project(texmesh_wasm LANGUAGES CXX)
if(NOT EMSCRIPTEN)
  message(FATAL_ERROR "web/wasm builds with emscripten: emcmake cmake -S web/wasm -B build/wasm")
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE MinSizeRel CACHE STRING "Build type" FORCE)
endif()
# What a page downloads: optimised for size (-Oz), which changes no floating-point result.
set(CMAKE_CXX_FLAGS_MINSIZEREL "-Oz -DNDEBUG")
set(root ${CMAKE_CURRENT_SOURCE_DIR}/../..)
# emcc's JavaScript optimizer needs Debian's node-acorn, which lives in /usr/share/nodejs: a Node.js that is
# not Debian's own does not look there.
set_property(GLOBAL PROPERTY RULE_LAUNCH_LINK "${CMAKE_COMMAND} -E env NODE_PATH=/usr/share/nodejs")

# tinygltf and nlohmann/json are header-only Debian packages; their headers are copied next to the build so
# that emscripten's own system headers, not the host's /usr/include, stand beside them.
set(deps ${CMAKE_CURRENT_BINARY_DIR}/debian-headers)
foreach(header IN ITEMS /usr/include/tiny_gltf.h /usr/include/nlohmann)
  if(NOT EXISTS ${header})
    message(FATAL_ERROR "${header} is missing: apt-get install libtinygltf-dev nlohmann-json3-dev")
  endif()
  file(COPY ${header} DESTINATION ${deps})
endforeach()

add_executable(texmesh_scheduler
  scheduler_api.cpp
  tinygltf_implementation.cpp
  ${root}/gltf_ext/src/accessor_data.cpp
  ${root}/gltf_ext/src/extension.cpp
  ${root}/gltf_ext/src/gltf_file.cpp
  ${root}/gltf_ext/src/gltf_container.cpp
  ${root}/gltf_ext/src/bundle_uri.cpp
  ${root}/gltf_ext/src/durable_write.cpp
  ${root}/gltf_ext/src/rate_distortion.cpp
  ${root}/gltf_ext/src/progressive_tile.cpp
  ${root}/gltf_ext/src/tile_addressing.cpp
  ${root}/gltf_ext/src/tile_tables.cpp
  ${root}/streamer/src/bundle_fetch.cpp
  ${root}/streamer/src/level_choice.cpp
  ${root}/streamer/src/rate_distortion_scheduler.cpp
  ${root}/streamer/src/stream_report.cpp
  ${root}/streamer/src/tile_plan.cpp
  ${root}/streamer/src/tile_scheduler.cpp
  ${root}/streamer/src/transfer_outcome.cpp
)
target_include_directories(texmesh_scheduler PRIVATE ${root}/gltf_ext/include ${root}/streamer/include ${root}/streamer/src)
target_include_directories(texmesh_scheduler SYSTEM PRIVATE ${deps})
target_compile_definitions(texmesh_scheduler PRIVATE TINYGLTF_NO_STB_IMAGE TINYGLTF_NO_STB_IMAGE_WRITE TINYGLTF_NO_EXTERNAL_IMAGE)
target_compile_options(texmesh_scheduler PRIVATE -Wall -Wextra -Wpedantic -Werror -Wshadow -fwasm-exceptions)
set(exports _tm_last_error _tm_open _tm_close _tm_choose_level _tm_mesh_step _tm_table_ranges _tm_set_tables _tm_start _tm_next
    _tm_completed _tm_failed _tm_report _tm_stream_plan _tm_stream_report _malloc _free)
list(JOIN exports "," exports)
target_link_options(texmesh_scheduler PRIVATE $<$<CONFIG:MinSizeRel>:-Oz> -fwasm-exceptions -sMODULARIZE=1 -sEXPORT_ES6=1 -sEXPORT_NAME=createTexmeshScheduler
  -sALLOW_MEMORY_GROWTH=1 -sENVIRONMENT=web,worker -sFILESYSTEM=0 -sEXPORTED_FUNCTIONS=${exports}
  -sEXPORTED_RUNTIME_METHODS=UTF8ToString,stringToUTF8,lengthBytesUTF8,HEAPU8)
set_target_properties(texmesh_scheduler PROPERTIES SUFFIX ".mjs" RUNTIME_OUTPUT_DIRECTORY ${root}/web/dist)
