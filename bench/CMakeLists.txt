# Benchmarks: each prints its numbers (not timed tests).
file(GLOB OOBLECK_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(src ${OOBLECK_BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE oobleck_core oobleck_warnings SUNDIALS::sunlinsolpcg SUNDIALS::sunlinsolspgmr)
  target_compile_definitions(${name} PRIVATE OOBLECK_SHARED_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data"
                             OOBLECK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endforeach()
