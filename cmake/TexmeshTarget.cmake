# Settings every texmesh target shares: warnings are errors, optional sanitizers.
set(TEXMESH_WARNINGS -Wall -Wextra -Wpedantic -Werror -Wshadow)

if(TEXMESH_FUZZ)
  # Coverage for libFuzzer in every texmesh object, with the sanitizers that turn bugs into reports.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
elseif(TEXMESH_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

function(texmesh_target_defaults target)
  target_compile_options(${target} PRIVATE ${TEXMESH_WARNINGS})
  target_compile_features(${target} PUBLIC cxx_std_20)
endfunction()

# texmesh_unit_test(NAME SOURCES src... LIBS lib... [LABEL l] [PROPERTIES name value...]): a GoogleTest
# binary registered with ctest, each test labelled "unit" unless told otherwise (one label: the discovered
# tests' properties cannot hold a list), with any further ctest properties.
function(texmesh_unit_test name)
  cmake_parse_arguments(ARG "" "LABEL" "SOURCES;LIBS;PROPERTIES" ${ARGN})
  if(NOT ARG_LABEL)
    set(ARG_LABEL unit)
  endif()
  add_executable(${name} ${ARG_SOURCES})
  texmesh_target_defaults(${name})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main GTest::gmock)
  target_compile_definitions(${name} PRIVATE
    TEXMESH_SHARED_DATA="${PROJECT_SOURCE_DIR}/../shared/data"
    TEXMESH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(${name} PROPERTIES LABELS ${ARG_LABEL} ${ARG_PROPERTIES} DISCOVERY_TIMEOUT 60)
endfunction()
