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

# OpenBLAS picks its kernels by CPU (CHOLMOD's supernodal factorizations call them), and the
# goldens hold to 1e-12: written with one kernel set, they differ by up to 1e-3 under another
# (chaotic cases amplify the round-off). Every test runs on the AVX2 set, which every x86-64 CPU
# of the last decade has (tests/regression/golden_series_test.cpp).
set(OOBLECK_TEST_ENV "OPENBLAS_CORETYPE=Haswell")
# Tests whose name starts with "Physics" are long: they carry the "physics" label.
gtest_discover_tests(oobleck_tests
  TEST_FILTER "-Physics*"
  PROPERTIES LABELS unit ENVIRONMENT "${OOBLECK_TEST_ENV}"
  DISCOVERY_TIMEOUT 60)
gtest_discover_tests(oobleck_tests
  TEST_FILTER "Physics*"
  TEST_SUFFIX ".physics"
  PROPERTIES LABELS physics ENVIRONMENT "${OOBLECK_TEST_ENV}"
  DISCOVERY_TIMEOUT 60)

# The analysis scripts (analysis/, Python with Debian's numpy, h5py, matplotlib) make their figures.
add_test(NAME analysis_scripts_make_their_figures COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/analysis/analysis_scripts_test.sh $<TARGET_FILE:oobleck> ${PROJECT_SOURCE_DIR}/analysis)
set_tests_properties(analysis_scripts_make_their_figures PROPERTIES LABELS unit TIMEOUT 300)
# sweep.csv and analysis/ read one implementation of the steady statistics: the same digits.
add_test(NAME sweep_csv_and_analysis_agree_to_the_last_digit COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/analysis/summary_agreement_test.sh $<TARGET_FILE:oobleck> ${PROJECT_SOURCE_DIR}/analysis)
set_tests_properties(sweep_csv_and_analysis_agree_to_the_last_digit PROPERTIES LABELS unit TIMEOUT 300)
# lfdem_compare.py reads LF_DEM's data files by name; its reference part needs ../shared/data (skipped without it).
add_test(NAME lfdem_compare_reads_lfdem_outputs
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/analysis/lfdem_compare_test.sh $<TARGET_FILE:oobleck> ${PROJECT_SOURCE_DIR}/analysis
                 ${PROJECT_SOURCE_DIR}/../shared/data/lfdem)
set_tests_properties(lfdem_compare_reads_lfdem_outputs PROPERTIES LABELS unit TIMEOUT 300 SKIP_RETURN_CODE 77)

# Every shipped case file (cases/, bench/) is accepted: grids plan their runs, single cases evaluate.
add_test(NAME shipped_cases_are_accepted
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cases/shipped_cases_test.sh $<TARGET_FILE:oobleck> ${PROJECT_SOURCE_DIR})
set_tests_properties(shipped_cases_are_accepted PROPERTIES LABELS unit TIMEOUT 120)

# The layer order, the 600-line file and 80-line function limits of docs/architecture.md: a new violation fails the suite.
add_test(NAME architecture_layers_and_sizes
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/architecture/check_layers.py ${PROJECT_SOURCE_DIR})
set_tests_properties(architecture_layers_and_sizes PROPERTIES LABELS unit TIMEOUT 60)

# Against a real single-node Slurm (label "slurm", `ctest --preset slurm`; root): the fixture
# starts scripts/slurm-local (installing slurm-wlm and munge if missing) and stops it after.
set(OOBLECK_SLURM_ENV "OOBLECK_SLURM_DIR=/tmp/oobleck-slurm-ctest;OOBLECK_SLURM_PORT=16827;SLURM_CONF=/tmp/oobleck-slurm-ctest/etc/slurm.conf")
add_test(NAME slurm_local_start COMMAND ${PROJECT_SOURCE_DIR}/scripts/slurm-local start)
add_test(NAME slurm_local_stop COMMAND ${PROJECT_SOURCE_DIR}/scripts/slurm-local stop)
set_tests_properties(slurm_local_start PROPERTIES FIXTURES_SETUP slurm LABELS slurm TIMEOUT 600 ENVIRONMENT "${OOBLECK_SLURM_ENV}")
set_tests_properties(slurm_local_stop PROPERTIES FIXTURES_CLEANUP slurm LABELS slurm TIMEOUT 120 ENVIRONMENT "${OOBLECK_SLURM_ENV}")
add_test(NAME slurm_array_sweep_equals_local_sweep
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/slurm/slurm_array_sweep_test.sh $<TARGET_FILE:oobleck> ${CMAKE_CURRENT_BINARY_DIR}/slurm-array)
add_test(NAME slurm_preempted_task_requeues_and_resumes
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/slurm/slurm_preemption_test.sh $<TARGET_FILE:oobleck> ${CMAKE_CURRENT_BINARY_DIR}/slurm-preempt ${PROJECT_SOURCE_DIR}/analysis scancel)
add_test(NAME slurm_time_limit_signal_requeues_and_resumes
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/slurm/slurm_preemption_test.sh $<TARGET_FILE:oobleck> ${CMAKE_CURRENT_BINARY_DIR}/slurm-time-limit ${PROJECT_SOURCE_DIR}/analysis time-limit)
set_tests_properties(slurm_array_sweep_equals_local_sweep slurm_preempted_task_requeues_and_resumes
                     slurm_time_limit_signal_requeues_and_resumes PROPERTIES
                     FIXTURES_REQUIRED slurm LABELS slurm TIMEOUT 300 RUN_SERIAL TRUE ENVIRONMENT "${OOBLECK_SLURM_ENV}")
