# Integration tests: the converter end to end, the CLI as users run it, and the real components that
# judge our output (Khronos glTF-Validator, three.js in headless Chromium).
find_package(tinyobjloader REQUIRED)

# Bundles of every real scan (.gltf and .glb), made once by the CLI (convert_scans below) and used by the
# tools that judge them and by the C++ tests that stream them. Tests that use them carry the label "scans"
# (the C++ ones that label alone), which the quick tier leaves out: they run after convert_scans, never
# against bundles of an older build.
set(TEXMESH_TEST_BUNDLES ${CMAKE_BINARY_DIR}/test-bundles)

# texmesh_integration_test(NAME SOURCES... LIBS... [SCAN_BUNDLES]): a GoogleTest binary that may run the CLI;
# SCAN_BUNDLES: its tests read the bundles convert_scans makes (test::scan_bundles()).
function(texmesh_integration_test name)
  cmake_parse_arguments(ARG "SCAN_BUNDLES" "" "" ${ARGN})
  if(ARG_SCAN_BUNDLES)
    texmesh_unit_test(${name} ${ARG_UNPARSED_ARGUMENTS} LABEL scans PROPERTIES FIXTURES_REQUIRED scan_bundles)
  else()
    texmesh_unit_test(${name} ${ARG_UNPARSED_ARGUMENTS} LABEL integration)
  endif()
  target_compile_definitions(${name} PRIVATE TEXMESH_CLI="$<TARGET_FILE:texmesh-gltf>" TEXMESH_TEST_BUNDLES="${TEXMESH_TEST_BUNDLES}")
  add_dependencies(${name} texmesh-gltf)
endfunction()

texmesh_integration_test(round_trip_tests SOURCES integration/round_trip_test.cpp
  LIBS texmesh::converter tinyobjloader::tinyobjloader)
texmesh_integration_test(cli_tests SOURCES integration/cli_test.cpp LIBS texmesh::gltf_ext)
texmesh_integration_test(tiles_tests SOURCES integration/tiles_test.cpp LIBS texmesh::converter libjpeg-turbo::turbojpeg)
texmesh_integration_test(progressive_tiles_tests SOURCES integration/progressive_tiles_test.cpp LIBS texmesh::converter texmesh::streamer libjpeg-turbo::turbojpeg)
texmesh_integration_test(bad_images_tests SOURCES integration/bad_images_test.cpp LIBS texmesh::converter libjpeg-turbo::turbojpeg PkgConfig::OIIO)
texmesh_integration_test(image_readers_tests SOURCES integration/image_readers_test.cpp LIBS texmesh::converter PNG::PNG PkgConfig::OIIO)
texmesh_integration_test(reduction_quality_tests SOURCES integration/reduction_quality_test.cpp LIBS texmesh::converter PkgConfig::OIIO)
texmesh_integration_test(stream_session_tests SOURCES integration/stream_session_test.cpp LIBS texmesh::converter texmesh::streamer SCAN_BUNDLES)
texmesh_integration_test(lod_bundle_tests SOURCES integration/lod_bundle_test.cpp LIBS texmesh::converter draco::draco)
texmesh_integration_test(material_maps_tests SOURCES integration/material_maps_test.cpp LIBS texmesh::converter texmesh::streamer SCAN_BUNDLES)

# The installed package (headers, static libraries, texmeshConfig.cmake) used by a project of its own.
# (Not in the sanitizer build: a consumer built without the sanitizers cannot link its libraries.)
if(NOT TEXMESH_SANITIZE)
  add_test(NAME install_consumer
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/scripts/install_consumer.sh ${CMAKE_BINARY_DIR} ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/test-install)
  set_tests_properties(install_consumer PROPERTIES LABELS integration TIMEOUT 300)
endif()

# The scans' bundles (TEXMESH_TEST_BUNDLES above), judged by the tools below.
add_test(NAME convert_scans
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/scripts/convert_scans.sh $<TARGET_FILE:texmesh-gltf> ${PROJECT_SOURCE_DIR}/../shared/data ${TEXMESH_TEST_BUNDLES})
set_tests_properties(convert_scans PROPERTIES FIXTURES_SETUP scan_bundles SKIP_RETURN_CODE 77 LABELS "integration;scans")

add_test(NAME khronos_validator
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/scripts/validate_bundles.sh ${TEXMESH_TEST_BUNDLES})
set_tests_properties(khronos_validator PROPERTIES FIXTURES_REQUIRED scan_bundles SKIP_RETURN_CODE 77 LABELS "integration;js")

add_test(NAME browser_render
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/scripts/render_bundles.sh ${TEXMESH_TEST_BUNDLES} ${CMAKE_BINARY_DIR}/test-screenshots)
set_tests_properties(browser_render PROPERTIES FIXTURES_REQUIRED scan_bundles SKIP_RETURN_CODE 77 LABELS "integration;js;browser"
  TIMEOUT 900 RUN_SERIAL TRUE)

# The streaming client end to end: local files, trace replay, nginx and python3 -m http.server on
# 127.0.0.1, injected faults, bad arguments; then over a network namespace shaped by tc to follow a trace.
set(TEXMESH_TRACES ${PROJECT_SOURCE_DIR}/../shared/data/traces)
add_test(NAME stream_client
  COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/scripts/stream_client_test.py $<TARGET_FILE:texmesh-gltf> ${TEXMESH_TEST_BUNDLES} ${TEXMESH_TRACES}
          ${CMAKE_BINARY_DIR}/test-stream)
set_tests_properties(stream_client PROPERTIES FIXTURES_REQUIRED scan_bundles SKIP_RETURN_CODE 77 LABELS "integration;network" TIMEOUT 600)
add_test(NAME stream_deadline
  COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/scripts/deadline_test.py $<TARGET_FILE:texmesh-gltf> ${TEXMESH_TEST_BUNDLES} ${CMAKE_BINARY_DIR}/test-deadline)
set_tests_properties(stream_deadline PROPERTIES FIXTURES_REQUIRED scan_bundles SKIP_RETURN_CODE 77 LABELS "integration;js;network" TIMEOUT 300 RUN_SERIAL TRUE)
add_test(NAME real_network
  COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/scripts/real_network_test.py $<TARGET_FILE:texmesh-gltf> ${TEXMESH_TEST_BUNDLES} ${TEXMESH_TRACES}
          ${CMAKE_BINARY_DIR}/test-real-network)
set_tests_properties(real_network PROPERTIES FIXTURES_REQUIRED scan_bundles SKIP_RETURN_CODE 77 LABELS "integration;js;network"
  TIMEOUT 600 RUN_SERIAL TRUE)

# The extension's conformance suite: valid bundles of every option set, and one bundle per case that breaks
# a single rule of the spec, each with the message validate must give (tests/conformance/cases.json).
add_test(NAME conformance
  COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/conformance/run_conformance.py $<TARGET_FILE:texmesh-gltf> $<TARGET_FILE:make_test_scan>
          ${CMAKE_BINARY_DIR}/test-conformance)
set_tests_properties(conformance PROPERTIES LABELS integration TIMEOUT 600)
add_test(NAME conformance_khronos
  COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/conformance/run_conformance.py $<TARGET_FILE:texmesh-gltf> $<TARGET_FILE:make_test_scan>
          ${CMAKE_BINARY_DIR}/test-conformance --khronos)
set_tests_properties(conformance_khronos PROPERTIES FIXTURES_REQUIRED conformance_bundles LABELS "integration;js" TIMEOUT 600)
add_test(NAME js_reader_agrees
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/scripts/reader_agrees.sh $<TARGET_FILE:texmesh-gltf> ${TEXMESH_TEST_BUNDLES})
set_tests_properties(js_reader_agrees PROPERTIES FIXTURES_REQUIRED scan_bundles SKIP_RETURN_CODE 77 LABELS "integration;js")

# validate on every converter output: the scans' bundles, deep.
add_test(NAME validate_scans
  COMMAND sh -c "status=0; for f in ${TEXMESH_TEST_BUNDLES}/*-gltf/*.gltf ${TEXMESH_TEST_BUNDLES}/*-glb/*.glb ${TEXMESH_TEST_BUNDLES}/edge-cases/*/*.gltf ${TEXMESH_TEST_BUNDLES}/from-glb/*/*.gltf; do [ -e \"$f\" ] || { echo 'SKIP: no bundles'; exit 77; }; $<TARGET_FILE:texmesh-gltf> validate --deep \"$f\" || status=1; done; exit $status")
set_tests_properties(validate_scans PROPERTIES FIXTURES_REQUIRED scan_bundles SKIP_RETURN_CODE 77 LABELS "integration;scans")
# Ajv, a complete JSON Schema 2020-12 implementation, against validate's schema verdict on the
# conformance suite's valid and broken bundles.
set_tests_properties(conformance PROPERTIES FIXTURES_SETUP conformance_bundles)
add_test(NAME schema_agrees
  COMMAND sh -c "node ${CMAKE_CURRENT_SOURCE_DIR}/js/schema_agrees.mjs $<TARGET_FILE:texmesh-gltf> ${CMAKE_BINARY_DIR}/test-conformance/valid/*/vase.gl* ${CMAKE_BINARY_DIR}/test-conformance/cases/*/vase.gl*")
set_tests_properties(schema_agrees PROPERTIES FIXTURES_REQUIRED conformance_bundles LABELS "integration;js")
