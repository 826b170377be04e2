# libFuzzer harnesses (OOBLECK_FUZZ=ON, in the "sanitize" preset's tree): one executable per *_fuzz.cpp.
# Run by scripts/fuzz (a bounded pass in CI, ≥ 1e5 inputs per harness in bench/fuzz).
file(GLOB OOBLECK_FUZZ_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_fuzz.cpp)
foreach(src ${OOBLECK_FUZZ_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE oobleck_core oobleck_warnings)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)  # tests/app/sbatch_reader.hpp
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer-no-link)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endforeach()
