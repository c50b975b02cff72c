find_package(GTest REQUIRED)
include(GoogleTest)

# One test executable per area; each test file is named for the code it checks.
function(granmix_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE granmix_engine GTest::gtest GTest::gtest_main GTest::gmock granmix_warnings)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/engine/src)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

granmix_test(engine_tests
  collision_rules_test.cpp
  motion_test.cpp
  event_queue_test.cpp
  simulation_test.cpp
  plate_test.cpp
  tc_model_test.cpp
)
granmix_test(theory_tests theory_test.cpp)
granmix_test(io_tests config_test.cpp h5_writer_test.cpp)
target_link_libraries(io_tests PRIVATE granmix_io)
target_compile_definitions(io_tests PRIVATE GRANMIX_ASSETS_DIR="${PROJECT_SOURCE_DIR}/assets")

# Micro-benchmarks (Google Benchmark), built but not run by ctest.
find_package(benchmark QUIET)
if(benchmark_FOUND)
  add_executable(engine_bench benchmarks/engine_bench.cpp)
  target_link_libraries(engine_bench PRIVATE granmix_engine benchmark::benchmark)
  target_include_directories(engine_bench PRIVATE ${PROJECT_SOURCE_DIR}/engine/src)
endif()

# The command line, as a user runs it: exit codes and messages for bad input.
add_test(NAME cli_bad_input COMMAND ${CMAKE_COMMAND}
  -DGRANMIX=$<TARGET_FILE:granmix> -DASSETS=${PROJECT_SOURCE_DIR}/assets
  -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_work
  -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_bad_input.cmake)
