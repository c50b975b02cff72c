# src/: the programs and the layers of libraries under them. Each library is
# one folder and one target, and links only the layers below it:
#
#   io/        granmix_io        configs (TOML), run and ensemble files (HDF5),   engine
#                                atomic writes
#   cli/       granmix_cli       what every command shares: exit statuses and     io, engine
#                                error messages, interrupts, progress line,
#                                memory check, running a spec to its end
#   campaign/  granmix_campaign  `granmix campaign`: ensembles on threads or MPI  cli, io, engine
#   validate/  granmix_validate  `granmix validate`: the engine against theory    engine
#   viewer_io/ granmix_viewer_io viewer/'s files: PNGs written atomically, and    viewer/, io
#                                the live viewer's configs and HDF5 (LiveFiles)
#   *.cpp      granmix           the program, one cmd_<name>.cpp per command      all, and viewer/
#              granmix-viewer    the live viewer (viewer_main.cpp)                viewer/, viewer_io, cli
#
# The include root of a library is build/src/include/<folder>/, which holds one
# thing: a link <folder> -> src/<folder>. That root is the library's PUBLIC
# include directory, so `#include "io/config.hpp"` reads as it always has but
# resolves only in targets that link granmix_io; an include of a layer that a
# target does not link fails to compile ("fatal error: io/config.hpp: No such
# file or directory"). Nothing exports src/ itself: the program's own headers
# (commands.hpp, ...) sit beside its sources, above every layer, and are found
# from there alone.
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
# FindHDF5, not pkg-config: libvtk9-dev also installs the OpenMPI HDF5 build;
# ask for the serial one explicitly. The C API only: granmix calls no C++ one.
set(HDF5_PREFER_PARALLEL FALSE)
find_package(HDF5 REQUIRED COMPONENTS C)

# granmix_layer(TARGET FOLDER): FOLDER's include root as TARGET's PUBLIC
# include directory (see above).
function(granmix_layer target folder)
  set(root ${CMAKE_CURRENT_BINARY_DIR}/include/${folder})
  file(MAKE_DIRECTORY ${root})
  file(CREATE_LINK ${CMAKE_CURRENT_SOURCE_DIR}/${folder} ${root}/${folder} SYMBOLIC)
  target_include_directories(${target} PUBLIC ${root})
endfunction()

# toml++ from Debian's headers, its implementation compiled once in
# io/toml_text.cpp rather than taken from libtomlplusplus.so: that build writes
# floats with 17 digits (0.90000000000000002), this one through std::to_chars
# in their shortest round-trip form. Every target that includes toml++ links
# granmix_toml, so all see the same configuration.
add_library(granmix_toml INTERFACE)
get_target_property(toml_include tomlplusplus::tomlplusplus INTERFACE_INCLUDE_DIRECTORIES)
target_include_directories(granmix_toml INTERFACE ${toml_include})
target_compile_definitions(granmix_toml INTERFACE TOML_HEADER_ONLY=0 TOML_FLOAT_CHARCONV=1)

add_library(granmix_io
  io/config.cpp
  io/config_keys.cpp
  io/toml_text.cpp
  io/spelling.cpp
  io/h5_writer.cpp
  io/atomic_file.cpp
  io/ensemble_writer.cpp
)
granmix_layer(granmix_io io)
target_include_directories(granmix_io PUBLIC ${HDF5_INCLUDE_DIRS})
target_compile_definitions(granmix_io PUBLIC ${HDF5_DEFINITIONS})
# io/version.hpp's text, from git at every build (cmake/version.cmake; a tree
# without .git gets the project's version and "commit unknown").
set(version_source ${CMAKE_CURRENT_BINARY_DIR}/generated/version.cpp)
add_custom_target(granmix_version_text
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DVERSION=${PROJECT_VERSION} -DOUT=${version_source}
          -P ${PROJECT_SOURCE_DIR}/cmake/version.cmake
  BYPRODUCTS ${version_source}
  COMMENT "granmix version from git")
target_sources(granmix_io PRIVATE ${version_source})
add_dependencies(granmix_io granmix_version_text)
target_link_libraries(granmix_io
  PUBLIC granmix_engine granmix_toml ${HDF5_C_LIBRARIES}
  PRIVATE granmix_warnings)

add_library(granmix_cli
  cli/errors.cpp
  cli/interrupt.cpp
  cli/progress.cpp
  cli/memory_check.cpp
  cli/run_one.cpp
)
granmix_layer(granmix_cli cli)
target_link_libraries(granmix_cli PUBLIC granmix_io granmix_engine PRIVATE CLI11::CLI11 granmix_warnings)

# `granmix validate`: the engine on reference cases against kinetic theory.
add_library(granmix_validate
  validate/cases.cpp
  validate/statistics.cpp
  validate/report.cpp
)
granmix_layer(granmix_validate validate)
target_link_libraries(granmix_validate PUBLIC granmix_engine PRIVATE Threads::Threads granmix_warnings)

# `granmix campaign`: ensembles on all cores, or over MPI ranks when built with MPI.
add_library(granmix_campaign
  campaign/plan.cpp
  campaign/checkpoint.cpp
  campaign/job.cpp
  campaign/resume.cpp
  campaign/aggregate.cpp
  campaign/dispatcher.cpp
  campaign/campaign.cpp
)
granmix_layer(granmix_campaign campaign)
target_link_libraries(granmix_campaign
  PUBLIC granmix_cli granmix_io granmix_engine Threads::Threads
  PRIVATE granmix_warnings)
find_package(MPI COMPONENTS C QUIET)
option(GRANMIX_WITH_MPI "granmix campaign over MPI ranks under mpirun (needs libopenmpi-dev)" ${MPI_C_FOUND})
if(GRANMIX_WITH_MPI)
  if(NOT MPI_C_FOUND)
    message(FATAL_ERROR "GRANMIX_WITH_MPI is ON but no MPI was found: install libopenmpi-dev or pass -DGRANMIX_WITH_MPI=OFF")
  endif()
  target_sources(granmix_campaign PRIVATE campaign/mpi_runner.cpp)
  target_link_libraries(granmix_campaign PRIVATE MPI::MPI_C)
  target_compile_definitions(granmix_campaign PRIVATE GRANMIX_WITH_MPI=1)
endif()
message(STATUS "granmix campaign over MPI: ${GRANMIX_WITH_MPI}")

add_executable(granmix
  main.cpp
  cmd_run.cpp
  cmd_bench.cpp
  cmd_validate.cpp
  cmd_campaign.cpp
  cmd_info.cpp
  run_summary.cpp
)
target_link_libraries(granmix PRIVATE
  granmix_campaign granmix_validate granmix_cli granmix_io granmix_engine CLI11::CLI11 granmix_warnings)

# `granmix render`, `figures`, `export`: headless drawing with viewer/ (VTK, OSMesa).
if(GRANMIX_WITH_VIEWER)
  add_library(granmix_viewer_io viewer_io/png_file.cpp viewer_io/io_live_files.cpp)
  granmix_layer(granmix_viewer_io viewer_io)
  target_link_libraries(granmix_viewer_io PUBLIC granmix_viewer granmix_io PRIVATE granmix_warnings)

  target_sources(granmix PRIVATE
    cmd_render.cpp cmd_figures.cpp cmd_export.cpp snapshot_file.cpp figure_input.cpp figure_table.cpp)
  target_link_libraries(granmix PRIVATE granmix_viewer_io granmix_offscreen)
  target_compile_definitions(granmix PRIVATE GRANMIX_WITH_VIEWER=1)

  add_executable(granmix-viewer viewer_main.cpp)
  target_link_libraries(granmix-viewer PRIVATE granmix_live granmix_viewer_io granmix_cli CLI11::CLI11 granmix_warnings)
endif()
