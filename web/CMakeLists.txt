# The browser runtime's native side: the WebAssembly scheduler's build (through Debian's emscripten, as a
# sub-build) and the native replay of its C interface that the tests hold it to.
option(TEXMESH_WASM "Build the browser runtime's WebAssembly scheduler into web/dist (needs emscripten)" ON)

if(TEXMESH_WASM)
  find_program(TEXMESH_EMCMAKE emcmake REQUIRED)
  set(wasm_build ${CMAKE_BINARY_DIR}/wasm)
  add_custom_target(texmesh_wasm ALL
    COMMAND ${TEXMESH_EMCMAKE} ${CMAKE_COMMAND} -S ${CMAKE_CURRENT_SOURCE_DIR}/wasm -B ${wasm_build} -G ${CMAKE_GENERATOR} > ${wasm_build}-configure.log
    COMMAND ${CMAKE_COMMAND} --build ${wasm_build}
    COMMENT "WebAssembly scheduler (emscripten) -> web/dist"
    USES_TERMINAL)
endif()

if(TEXMESH_BUILD_TESTS)
  add_executable(scheduler_replay wasm/scheduler_api.cpp test/scheduler_replay.cpp)
  texmesh_target_defaults(scheduler_replay)
  target_include_directories(scheduler_replay PRIVATE ${PROJECT_SOURCE_DIR}/streamer/src)
  target_link_libraries(scheduler_replay PRIVATE texmesh::streamer)
endif()

if(TEXMESH_BUILD_TESTS AND TEXMESH_WASM)
  add_test(NAME wasm_agrees
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test/wasm_agrees.sh $<TARGET_FILE:scheduler_replay> ${CMAKE_BINARY_DIR}/test-bundles
            ${PROJECT_SOURCE_DIR}/../shared/data/traces)
  set_tests_properties(wasm_agrees PROPERTIES FIXTURES_REQUIRED scan_bundles SKIP_RETURN_CODE 77 LABELS "integration;js" TIMEOUT 300)
  add_test(NAME stream_plan_agrees
    COMMAND sh -c "[ -f ${CMAKE_BINARY_DIR}/test-bundles/Maria-glb/Maria.glb ] || { echo 'SKIP: no Maria bundle (the shared test data is absent)'; exit 77; }; for core in Maria-glb/Maria.glb usnm_1145291-glb/usnm_1145291.glb; do node ${CMAKE_CURRENT_SOURCE_DIR}/test/stream_plan_agrees.mjs ${CMAKE_BINARY_DIR}/test-bundles/$core || exit 1; done")
  set_tests_properties(stream_plan_agrees PROPERTIES FIXTURES_REQUIRED scan_bundles SKIP_RETURN_CODE 77 LABELS "integration;js" TIMEOUT 300)
  add_test(NAME browser_stream
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test/browser_stream.sh ${CMAKE_BINARY_DIR}/test-bundles ${PROJECT_SOURCE_DIR}/../shared/data/traces
            ${CMAKE_BINARY_DIR}/test-browser-stream $<TARGET_FILE:texmesh-gltf>)
  # Alone: the deadline is measured on the page's clock, which other tests' load would bend.
  set_tests_properties(browser_stream PROPERTIES FIXTURES_REQUIRED scan_bundles SKIP_RETURN_CODE 77 LABELS "integration;js;browser;network"
    TIMEOUT 1200 RUN_SERIAL TRUE)
  add_test(NAME view_page
    COMMAND sh -c "[ -f ${CMAKE_BINARY_DIR}/test-bundles/Maria-gltf/Maria.gltf ] || { echo 'SKIP: no Maria bundle (the shared test data is absent)'; exit 77; }; node ${CMAKE_CURRENT_SOURCE_DIR}/test/view_page.mjs $<TARGET_FILE:texmesh-gltf> ${CMAKE_BINARY_DIR}/test-bundles/Maria-gltf ${CMAKE_BINARY_DIR}/test-view ${PROJECT_SOURCE_DIR}/../shared/data/meshes/spot/spot.obj")
  set_tests_properties(view_page PROPERTIES FIXTURES_REQUIRED scan_bundles SKIP_RETURN_CODE 77 LABELS "integration;js;browser" TIMEOUT 300 RUN_SERIAL TRUE)
endif()
