# Fast tests (default label "unit") and longer physics checks (label "physics").
find_package(GTest REQUIRED)
include(GoogleTest)

file(GLOB_RECURSE OOBLECK_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
add_executable(oobleck_tests ${OOBLECK_TEST_SOURCES} test_support.cpp)
target_include_directories(oobleck_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(oobleck_tests PRIVATE oobleck_core oobleck_warnings GTest::gtest_main)
target_compile_definitions(oobleck_tests PRIVATE
  OOBLECK_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  OOBLECK_SHARED_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data"
  OOBLECK_BINARY="$<TARGET_FILE:oobleck>")
add_dependencies(oobleck_tests oobleck)

# Tests whose name starts with "Physics" are long: they carry the "physics" label.
gtest_discover_tests(oobleck_tests
  TEST_FILTER "-Physics*"
  PROPERTIES LABELS unit
  DISCOVERY_TIMEOUT 60)
gtest_discover_tests(oobleck_tests
  TEST_FILTER "Physics*"
  TEST_SUFFIX ".physics"
  PROPERTIES LABELS physics
  DISCOVERY_TIMEOUT 60)

# The analysis scripts (analysis/, Python with Debian's numpy, h5py, matplotlib) make their figures.
add_test(NAME analysis_scripts_make_their_figures COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/analysis/analysis_scripts_test.sh $<TARGET_FILE:oobleck> ${PROJECT_SOURCE_DIR}/analysis)
set_tests_properties(analysis_scripts_make_their_figures PROPERTIES LABELS unit TIMEOUT 300)
# lfdem_compare.py reads LF_DEM's data files by name; its reference part needs ../shared/data (skipped without it).
add_test(NAME lfdem_compare_reads_lfdem_outputs
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/analysis/lfdem_compare_test.sh $<TARGET_FILE:oobleck> ${PROJECT_SOURCE_DIR}/analysis
                 ${PROJECT_SOURCE_DIR}/../shared/data/lfdem)
set_tests_properties(lfdem_compare_reads_lfdem_outputs PROPERTIES LABELS unit TIMEOUT 300 SKIP_RETURN_CODE 77)

# The layer order, the 600-line file and 80-line function limits of docs/architecture.md: a new violation fails the suite.
add_test(NAME architecture_layers_and_sizes
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/architecture/check_layers.py ${PROJECT_SOURCE_DIR})
set_tests_properties(architecture_layers_and_sizes PROPERTIES LABELS unit TIMEOUT 60)
