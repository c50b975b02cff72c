# The programs and their I/O (TOML config, HDF5 output).
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
# FindHDF5, not pkg-config: libvtk9-dev also installs the OpenMPI HDF5 build;
# ask for the serial one explicitly.
set(HDF5_PREFER_PARALLEL FALSE)
find_package(HDF5 REQUIRED COMPONENTS C CXX)

add_library(granmix_io
  io/config.cpp
  io/h5_writer.cpp
  io/atomic_file.cpp
)
target_include_directories(granmix_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${HDF5_INCLUDE_DIRS})
target_compile_definitions(granmix_io PUBLIC ${HDF5_DEFINITIONS} PRIVATE GRANMIX_VERSION="${PROJECT_VERSION}")
target_link_libraries(granmix_io
  PUBLIC granmix_engine ${HDF5_CXX_LIBRARIES} ${HDF5_LIBRARIES}
  PRIVATE tomlplusplus::tomlplusplus granmix_warnings)

add_executable(granmix
  main.cpp
  cmd_run.cpp
  cmd_bench.cpp
  progress.cpp
)
target_link_libraries(granmix PRIVATE granmix_io granmix_engine CLI11::CLI11 granmix_warnings)
