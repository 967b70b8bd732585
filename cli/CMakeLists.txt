# The converter is a module loaded by `convert` alone (cli/convert_module.h), and OpenImageIO's readers a
# module it loads for the first texture that is neither JPEG nor PNG (cli/images_module.h); the HTTP
# transport and libcurl one loaded by `stream` from a URL alone (cli/http_module.h).
add_library(texmesh_convert_module MODULE convert_module.cpp images_loader.cpp module_loader.cpp)
set_target_properties(texmesh_convert_module PROPERTIES PREFIX "" OUTPUT_NAME texmesh-convert)
texmesh_target_defaults(texmesh_convert_module)
target_compile_definitions(texmesh_convert_module PRIVATE TEXMESH_IMAGES_MODULE="$<TARGET_FILE_NAME:texmesh_images_module>")
target_link_libraries(texmesh_convert_module PRIVATE texmesh_converter_core ${CMAKE_DL_LIBS})
add_library(texmesh_images_module MODULE images_module.cpp)
set_target_properties(texmesh_images_module PROPERTIES PREFIX "" OUTPUT_NAME texmesh-images)
texmesh_target_defaults(texmesh_images_module)
target_link_libraries(texmesh_images_module PRIVATE texmesh_image_formats)
target_include_directories(texmesh_images_module PRIVATE $<TARGET_PROPERTY:texmesh_converter_core,INTERFACE_INCLUDE_DIRECTORIES>)
add_library(texmesh_http_module MODULE http_module.cpp)
set_target_properties(texmesh_http_module PROPERTIES PREFIX "" OUTPUT_NAME texmesh-http)
texmesh_target_defaults(texmesh_http_module)
target_link_libraries(texmesh_http_module PRIVATE texmesh::streamer)

add_executable(texmesh-gltf main.cpp terminal_progress.cpp cmd_convert.cpp module_loader.cpp executable_modules.cpp cmd_inspect.cpp cmd_extract.cpp cmd_simulate.cpp cmd_stream.cpp
  cmd_validate.cpp cmd_view.cpp static_server.cpp step_times.cpp atomic_output.cpp process_clock.cpp units.cpp conversion_heap.cpp)
texmesh_target_defaults(texmesh-gltf)
# The converter's headers only (ConvertOptions is plain data); its code comes from the module.
target_include_directories(texmesh-gltf PRIVATE $<TARGET_PROPERTY:texmesh_converter_core,INTERFACE_INCLUDE_DIRECTORIES>)
target_compile_definitions(texmesh-gltf PRIVATE TEXMESH_CONVERT_MODULE="$<TARGET_FILE_NAME:texmesh_convert_module>" TEXMESH_HTTP_MODULE="$<TARGET_FILE_NAME:texmesh_http_module>" TEXMESH_WEB_DIR="${PROJECT_SOURCE_DIR}/web")
target_link_libraries(texmesh-gltf PRIVATE texmesh::streamer texmesh::gltf_ext CLI11::CLI11 ${CMAKE_DL_LIBS})
target_link_options(texmesh-gltf PRIVATE "LINKER:--as-needed")
add_dependencies(texmesh-gltf texmesh_convert_module texmesh_images_module texmesh_http_module)

if(TEXMESH_BUILD_TESTS)
  texmesh_unit_test(static_server_tests SOURCES test/static_server_test.cpp static_server.cpp LIBS texmesh::gltf_ext)
  target_include_directories(static_server_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  texmesh_unit_test(step_times_tests SOURCES test/step_times_test.cpp step_times.cpp)
  target_include_directories(step_times_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  texmesh_unit_test(conversion_heap_tests SOURCES test/conversion_heap_test.cpp conversion_heap.cpp)
  target_include_directories(conversion_heap_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  add_test(NAME heavy_libraries_stay_in_modules
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test/heavy_libraries_stay_in_modules.sh $<TARGET_FILE:texmesh-gltf>
            $<TARGET_FILE:texmesh_convert_module> $<TARGET_FILE:texmesh_images_module> $<TARGET_FILE:texmesh_http_module>)
  set_tests_properties(heavy_libraries_stay_in_modules PROPERTIES LABELS unit)
  add_test(NAME image_formats_module
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test/image_formats_module.sh $<TARGET_FILE:texmesh-gltf> $<TARGET_FILE:make_test_scan>
            ${CMAKE_CURRENT_BINARY_DIR}/image-formats-module)
  set_tests_properties(image_formats_module PROPERTIES LABELS integration)
endif()
