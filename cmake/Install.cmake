# `cmake --install`: the three libraries, their headers and a package config with namespaced targets
# (find_package(texmesh) then texmesh::gltf_ext, texmesh::converter, texmesh::streamer). The link-order
# fix for Debian's libdraco travels as an interface link option of texmesh::gltf_ext.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
install(TARGETS texmesh_gltf_ext texmesh_converter_core texmesh_image_formats texmesh_converter texmesh_streamer EXPORT texmeshTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
foreach(dir gltf_ext converter streamer)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/${dir}/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endforeach()
set(TEXMESH_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/texmesh)
install(EXPORT texmeshTargets NAMESPACE texmesh:: DESTINATION ${TEXMESH_CMAKE_DIR})
configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/texmeshConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/texmeshConfig.cmake
  INSTALL_DESTINATION ${TEXMESH_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/texmeshConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/texmeshConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/texmeshConfigVersion.cmake DESTINATION ${TEXMESH_CMAKE_DIR})
