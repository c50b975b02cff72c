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
  riding_test.cpp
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
  RidingThePlate.ABedBalancesItsEnergyWithRidingGrainsAndNeverOverlaps
  TcModel.WithoutItTheSameRunStallsInInelasticCollapse
  TcModel.HalvingTcDoesNotChangeTheObservables)
granmix_test(theory_tests theory_test.cpp rough_theory_test.cpp)
granmix_discover_tests(theory_tests PROPERTIES TIMEOUT 600 SLOW *MonteCarlo*)
granmix_test(io_tests config_test.cpp config_keys_test.cpp h5_writer_test.cpp determinism_test.cpp)
target_link_libraries(io_tests PRIVATE granmix_io)
target_compile_definitions(io_tests PRIVATE GRANMIX_ASSETS_DIR="${PROJECT_SOURCE_DIR}/assets"
  GRANMIX_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
granmix_discover_tests(io_tests PROPERTIES TIMEOUT 600 SLOW Determinism.TheQuickRunIsPinnedBitForBit)

# docs/file-format.md against the files the writers write.
granmix_test(file_format_tests file_format_test.cpp)
target_link_libraries(file_format_tests PRIVATE granmix_campaign)
target_compile_definitions(file_format_tests PRIVATE
  GRANMIX_DOCS_DIR="${PROJECT_SOURCE_DIR}/docs" GRANMIX_ASSETS_DIR="${PROJECT_SOURCE_DIR}/assets")
granmix_discover_tests(file_format_tests PROPERTIES TIMEOUT 600)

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

# docs/examples/plot_run.py (h5py and matplotlib from Debian) on a small run.
add_test(NAME example_plot_run COMMAND ${CMAKE_COMMAND}
  -DGRANMIX=$<TARGET_FILE:granmix> -DPYTHON=/usr/bin/python3 -DSOURCE=${PROJECT_SOURCE_DIR}
  -DWORK=${CMAKE_CURRENT_BINARY_DIR}/example_work -P ${CMAKE_CURRENT_SOURCE_DIR}/example_plot_run.cmake)
set_tests_properties(example_plot_run PROPERTIES LABELS slow)

# `granmix --version` (from git, or the fallback without .git) and `--help`.
add_test(NAME cli_version_and_help COMMAND ${CMAKE_COMMAND}
  -DGRANMIX=$<TARGET_FILE:granmix> -DSOURCE=${PROJECT_SOURCE_DIR} -DWORK=${CMAKE_CURRENT_BINARY_DIR}/version_work
  -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_version.cmake)
set_tests_properties(cli_version_and_help PROPERTIES LABELS fast)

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
  GRANMIX_ASSETS_DIR="${PROJECT_SOURCE_DIR}/assets"
  GRANMIX_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
# fast: the plan, seeds, lock, writer and memory check; slow: whatever runs
# campaigns or the granmix program
granmix_discover_tests(campaign_tests PROPERTIES TIMEOUT 600 SLOW
  Aggregate.* CampaignCheckpoint.* CampaignCommand.* CampaignResume.* CampaignRun.* RunCommand.* InfoCommand.*)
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
  target_link_libraries(render_tests PRIVATE
    granmix_offscreen granmix_viewer_io qpdf::libqpdf GTest::gtest GTest::gtest_main granmix_warnings)
  add_executable(render_cli_tests render_cli_test.cpp)
  target_link_libraries(render_cli_tests PRIVATE
    granmix_offscreen granmix_campaign granmix_io GTest::gtest GTest::gtest_main granmix_warnings)
  add_dependencies(render_cli_tests granmix)
  target_compile_definitions(render_cli_tests PRIVATE
    GRANMIX_BINARY="$<TARGET_FILE:granmix>"
    GRANMIX_TEST_WORK_DIR="${CMAKE_CURRENT_BINARY_DIR}/render_work"
    GRANMIX_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
  foreach(t render_tests render_cli_tests)
    granmix_discover_tests(${t} LABEL gui PROPERTIES TIMEOUT 600 ENVIRONMENT_MODIFICATION "DISPLAY=unset:")
  endforeach()
endif()

# The live viewer. The engine/UI hand-off (Worker, TripleBuffer), plain and
# under ThreadSanitizer; then the program: bad input refused before a window
# opens (no X server), and under Xvfb (Mesa software GL) its scripted mode,
# mouse and keys driven by xdotool.
if(GRANMIX_WITH_VIEWER)
  add_executable(worker_tests worker_test.cpp)
  target_link_libraries(worker_tests PRIVATE granmix_worker granmix_viewer_io GTest::gtest GTest::gtest_main granmix_warnings)
  granmix_discover_tests(worker_tests PROPERTIES TIMEOUT 300 SLOW Worker.TheReaderNeverWaitsForALongBatch)

  # The worker, the test and a copy of the engine are instrumented
  # (granmix_io is not: it runs on the worker thread only). Any report fails
  # the test (halt_on_error).
  if(NOT GRANMIX_SANITIZE)
    get_target_property(engine_sources granmix_engine SOURCES)
    get_target_property(engine_dir granmix_engine SOURCE_DIR)
    list(TRANSFORM engine_sources PREPEND ${engine_dir}/ REGEX "^[^/]")
    add_executable(worker_tsan_tests worker_test.cpp ${PROJECT_SOURCE_DIR}/viewer/worker.cpp
      ${PROJECT_SOURCE_DIR}/src/viewer_io/io_live_files.cpp ${engine_sources})
    target_include_directories(worker_tsan_tests PRIVATE
      ${PROJECT_SOURCE_DIR}/viewer ${PROJECT_BINARY_DIR}/src/include/viewer_io ${engine_dir}/include ${engine_dir}/src)
    target_compile_options(worker_tsan_tests PRIVATE -fsanitize=thread -fno-omit-frame-pointer -g -O1)
    target_link_options(worker_tsan_tests PRIVATE -fsanitize=thread)
    target_link_libraries(worker_tsan_tests PRIVATE granmix_io Eigen3::Eigen Threads::Threads GTest::gtest GTest::gtest_main)
    granmix_discover_tests(worker_tsan_tests PREFIX tsan. LABEL slow
      PROPERTIES TIMEOUT 600 ENVIRONMENT "TSAN_OPTIONS=halt_on_error=1:second_deadlock_stack=1")
  endif()

  set(viewer_config ${PROJECT_SOURCE_DIR}/assets/viewer_small.toml)
  add_test(NAME viewer_bad_input COMMAND ${CMAKE_COMMAND}
    -DVIEWER=$<TARGET_FILE:granmix-viewer> -DCONFIG=${viewer_config} -P ${CMAKE_CURRENT_SOURCE_DIR}/viewer_bad_input.cmake)
  set_tests_properties(viewer_bad_input PROPERTIES LABELS gui TIMEOUT 120)

  add_executable(viewer_screenshot_check viewer_screenshot_check.cpp)
  target_link_libraries(viewer_screenshot_check PRIVATE granmix_viewer granmix_warnings)
  add_executable(viewer_scene_diff viewer_scene_diff.cpp)
  target_link_libraries(viewer_scene_diff PRIVATE granmix_viewer granmix_warnings)
  find_program(XVFB_RUN xvfb-run)
  find_program(XDOTOOL xdotool)
  if(XVFB_RUN)
    add_test(NAME viewer_xvfb_screenshot COMMAND ${CMAKE_COMMAND}
      -DVIEWER=$<TARGET_FILE:granmix-viewer> -DCHECKER=$<TARGET_FILE:viewer_screenshot_check>
      -DXVFB_RUN=${XVFB_RUN} -DCONFIG=${viewer_config} -DWORK=${CMAKE_CURRENT_BINARY_DIR}/viewer_xvfb
      -P ${CMAKE_CURRENT_SOURCE_DIR}/viewer_xvfb.cmake)
    set_tests_properties(viewer_xvfb_screenshot PROPERTIES LABELS gui TIMEOUT 400)
    # Rough spheres: the T_rot / T_tr plot beside the others.
    add_test(NAME viewer_xvfb_rough_spheres COMMAND ${CMAKE_COMMAND}
      -DVIEWER=$<TARGET_FILE:granmix-viewer> -DCHECKER=$<TARGET_FILE:viewer_screenshot_check>
      -DXVFB_RUN=${XVFB_RUN} -DCONFIG=${viewer_config} -DWORK=${CMAKE_CURRENT_BINARY_DIR}/viewer_xvfb_rough
      "-DARGS=--set;collisions.tangential_restitution=0.5" -DPLOTS=rotation
      -P ${CMAKE_CURRENT_SOURCE_DIR}/viewer_xvfb.cmake)
    set_tests_properties(viewer_xvfb_rough_spheres PROPERTIES LABELS gui TIMEOUT 400)
    add_test(NAME viewer_three_species COMMAND ${CMAKE_COMMAND}
      -DVIEWER=$<TARGET_FILE:granmix-viewer> -DXVFB_RUN=${XVFB_RUN}
      -DCONFIG=${viewer_config} -DWORK=${CMAKE_CURRENT_BINARY_DIR}/viewer_species
      -P ${CMAKE_CURRENT_SOURCE_DIR}/viewer_species.cmake)
    set_tests_properties(viewer_three_species PROPERTIES LABELS gui TIMEOUT 300)
    add_test(NAME viewer_memory_with_run_time COMMAND ${CMAKE_COMMAND}
      -DVIEWER=$<TARGET_FILE:granmix-viewer> -DXVFB_RUN=${XVFB_RUN}
      -DCONFIG=${viewer_config} -DWORK=${CMAKE_CURRENT_BINARY_DIR}/viewer_memory
      -P ${CMAKE_CURRENT_SOURCE_DIR}/viewer_memory.cmake)
    set_tests_properties(viewer_memory_with_run_time PROPERTIES LABELS gui TIMEOUT 600)
  else()
    message(STATUS "xvfb-run not found: the live viewer's window tests are not built (apt-get install xvfb xauth)")
  endif()
  # SCRIPT VIEWER [ARGS] CONFIG WORKDIR under Xvfb, the mouse and keys driven by xdotool.
  function(granmix_xdotool_test name script)
    add_test(NAME ${name} COMMAND ${XVFB_RUN} -a -s "-screen 0 1200x800x24" ${CMAKE_CURRENT_SOURCE_DIR}/${script}
      $<TARGET_FILE:granmix-viewer> ${ARGN} ${viewer_config} ${CMAKE_CURRENT_BINARY_DIR}/${name})
    set_tests_properties(${name} PROPERTIES LABELS gui TIMEOUT 300 RUN_SERIAL TRUE)
  endfunction()
  if(XVFB_RUN AND XDOTOOL)
    # a left drag orbits and the wheel zooms
    granmix_xdotool_test(viewer_mouse_orbit_and_zoom viewer_mouse.sh $<TARGET_FILE:viewer_scene_diff>)
    # a middle drag pans; keys 3 (top view) and . (step)
    granmix_xdotool_test(viewer_pan_and_keys viewer_keys.sh $<TARGET_FILE:viewer_scene_diff>)
    # short taps and clicks at two frames a second: none lost, none merged
    granmix_xdotool_test(viewer_taps_at_a_low_frame_rate viewer_taps.sh)
  endif()
endif()
