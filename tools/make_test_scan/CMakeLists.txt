add_executable(make_test_scan make_test_scan.cpp)
texmesh_target_defaults(make_test_scan)
target_link_libraries(make_test_scan PRIVATE PkgConfig::OIIO CLI11::CLI11)
