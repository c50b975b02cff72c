find_package(GTest REQUIRED)
include(GoogleTest)
include(${CMAKE_CURRENT_SOURCE_DIR}/labels.cmake)

# One test executable per area; each test file is named for the code it
# checks (engine/src/X.cpp or X.hpp: tests/X_test.cpp).
function(granmix_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE granmix_engine GTest::gtest GTest::gtest_main GTest::gmock granmix_warnings)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/engine/src)
endfunction()

granmix_test(engine_tests
  cell_grid_test.cpp
  collision_rules_test.cpp
  engine_test.cpp
  event_queue_test.cpp
  initial_state_test.cpp
  motion_test.cpp
  parameters_test.cpp
  plate_test.cpp
  random_test.cpp
  sampler_test.cpp
  sampling_grid_test.cpp
  serialize_test.cpp
  simulation_test.cpp
  spec_test.cpp
  statistics_test.cpp
  rough_test.cpp
  tc_model_test.cpp
  viscoelastic_test.cpp
)
granmix_discover_tests(engine_tests PROPERTIES TIMEOUT 600 SLOW
  ElasticGas.ConservesEnergyAndMomentumOverAMillionCollisions
  ElasticGas.CollisionFrequencyMatchesEnskogAtPackingFractionTwentyPercent
  ElasticMixture.UnequalDiametersCollideAtTheEnskogRatesWithBmcslContactValues
  HeightProfiles.TheFitErrorFromTimeBlocksMatchesTheScatterBetweenRuns
  PlateContact.AgreesWithAFineBruteForceSearch
  TcModel.WithoutItTheSameRunStallsInInelasticCollapse
  TcModel.HalvingTcDoesNotChangeTheObservables)
granmix_test(theory_tests theory_test.cpp rough_theory_test.cpp)
granmix_discover_tests(theory_tests PROPERTIES TIMEOUT 600 SLOW *MonteCarlo*)
granmix_test(io_tests config_test.cpp config_keys_test.cpp h5_writer_test.cpp determinism_test.cpp)
target_link_libraries(io_tests PRIVATE granmix_io)
target_compile_definitions(io_tests PRIVATE GRANMIX_ASSETS_DIR="${PROJECT_SOURCE_DIR}/assets")
granmix_discover_tests(io_tests PROPERTIES TIMEOUT 600 SLOW Determinism.TheQuickRunIsPinnedBitForBit)

# `granmix validate`: its statistics (unit tests), and the quick validation
# itself, the engine against kinetic theory (about half a minute on 2 cores).
granmix_test(validate_tests validate_test.cpp)
target_link_libraries(validate_tests PRIVATE granmix_validate)
granmix_discover_tests(validate_tests PROPERTIES TIMEOUT 600)
add_test(NAME validate_quick COMMAND $<TARGET_FILE:granmix> validate --quick --quiet)
# A seed beyond 2^64 - 1 is refused by name (CLI11 took the largest and went on).
add_test(NAME validate_seed_too_large COMMAND $<TARGET_FILE:granmix> validate --quick --seed 99999999999999999999999)
set_tests_properties(validate_seed_too_large PROPERTIES LABELS fast
  PASS_REGULAR_EXPRESSION "--seed: must be a whole number from 0 to 18446744073709551615")
set_tests_properties(validate_quick PROPERTIES LABELS slow TIMEOUT 600 PROCESSORS 2)

# Micro-benchmarks (Google Benchmark), built but not run by ctest.
find_package(benchmark QUIET)
if(benchmark_FOUND)
  add_executable(engine_bench benchmarks/engine_bench.cpp)
  target_link_libraries(engine_bench PRIVATE granmix_engine benchmark::benchmark)
  target_include_directories(engine_bench PRIVATE ${PROJECT_SOURCE_DIR}/engine/src)
  if(GRANMIX_WITH_VIEWER)
    add_executable(scene_bench benchmarks/scene_bench.cpp)
    target_link_libraries(scene_bench PRIVATE granmix_offscreen benchmark::benchmark)
  endif()
endif()

# The command line, as a user runs it: exit codes and messages for bad input.
add_test(NAME cli_bad_input COMMAND ${CMAKE_COMMAND}
  -DGRANMIX=$<TARGET_FILE:granmix> -DASSETS=${PROJECT_SOURCE_DIR}/assets
  -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_work
  -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_bad_input.cmake)

# `granmix bench --repeat`: the windows start from the same state.
add_test(NAME cli_bench_repeats_the_same_work COMMAND ${CMAKE_COMMAND}
  -DGRANMIX=$<TARGET_FILE:granmix> -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_bench.cmake)
add_test(NAME cli_full_disk COMMAND ${CMAKE_COMMAND}
  -DGRANMIX=$<TARGET_FILE:granmix> -DASSETS=${PROJECT_SOURCE_DIR}/assets
  -DWORK=${CMAKE_CURRENT_BINARY_DIR}/full_disk_work -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_full_disk.cmake)
add_test(NAME cli_bench_bad_input COMMAND ${CMAKE_COMMAND}
  -DGRANMIX=$<TARGET_FILE:granmix> -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_bench_bad_input.cmake)
set_tests_properties(cli_bad_input cli_bench_repeats_the_same_work cli_full_disk cli_bench_bad_input
  PROPERTIES LABELS slow)

# `granmix campaign`: seeds, [ensemble], aggregation, resume after kill -9
# (forks the real binary), checkpoints.
granmix_test(campaign_tests campaign_test.cpp)
target_link_libraries(campaign_tests PRIVATE granmix_campaign)
add_dependencies(campaign_tests granmix)
target_compile_definitions(campaign_tests PRIVATE
  GRANMIX_BINARY="$<TARGET_FILE:granmix>"
  GRANMIX_TEST_WORK_DIR="${CMAKE_CURRENT_BINARY_DIR}/campaign_work"
  GRANMIX_ASSETS_DIR="${PROJECT_SOURCE_DIR}/assets")
# fast: the plan, seeds, lock, writer and memory check; slow: whatever runs
# campaigns or the granmix program
granmix_discover_tests(campaign_tests PROPERTIES TIMEOUT 600 SLOW
  Aggregate.* CampaignCheckpoint.* CampaignCommand.* CampaignResume.* CampaignRun.* RunCommand.*)
# The same campaign over 2 MPI ranks and over threads: the same ensemble.h5.
find_program(GRANMIX_H5DIFF h5diff)
if(GRANMIX_WITH_MPI AND MPIEXEC_EXECUTABLE AND GRANMIX_H5DIFF)
  add_test(NAME campaign_mpi COMMAND ${CMAKE_COMMAND}
    -DGRANMIX=$<TARGET_FILE:granmix> -DMPIEXEC=${MPIEXEC_EXECUTABLE} -DH5DIFF=${GRANMIX_H5DIFF}
    -DWORK=${CMAKE_CURRENT_BINARY_DIR}/campaign_mpi_work
    -P ${CMAKE_CURRENT_SOURCE_DIR}/campaign_mpi.cmake)
  set_tests_properties(campaign_mpi PROPERTIES LABELS mpi TIMEOUT 300)
endif()

# viewer/ without a display (OSMesa): the context, scene and plots
# (render_tests), and `granmix render`, `figures`, `export` as a user runs
# them (render_cli_tests). DISPLAY is unset: nothing may need an X server.
if(GRANMIX_WITH_VIEWER)
  add_executable(render_tests render_test.cpp)
  find_package(qpdf REQUIRED)  # render_test.cpp reads the PDFs back
  target_compile_definitions(render_tests PRIVATE POINTERHOLDER_TRANSITION=4)
  target_link_libraries(render_tests PRIVATE granmix_offscreen qpdf::libqpdf GTest::gtest GTest::gtest_main granmix_warnings)
  add_executable(render_cli_tests render_cli_test.cpp)
  target_link_libraries(render_cli_tests PRIVATE
    granmix_offscreen granmix_campaign granmix_io GTest::gtest GTest::gtest_main granmix_warnings)
  add_dependencies(render_cli_tests granmix)
  target_compile_definitions(render_cli_tests PRIVATE
    GRANMIX_BINARY="$<TARGET_FILE:granmix>"
    GRANMIX_TEST_WORK_DIR="${CMAKE_CURRENT_BINARY_DIR}/render_work")
  foreach(t render_tests render_cli_tests)
    granmix_discover_tests(${t} LABEL gui PROPERTIES TIMEOUT 600 ENVIRONMENT_MODIFICATION "DISPLAY=unset:")
  endforeach()
endif()
