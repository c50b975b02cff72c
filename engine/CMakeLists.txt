# The physics engine: no files, no windows, no VTK. Eigen is the only dependency.
add_library(granmix_engine
  src/spec.cpp
  src/parameters.cpp
  src/simulation.cpp
  src/engine.cpp
  src/initial_state.cpp
  src/sampler.cpp
  src/event_queue.cpp
  src/theory.cpp
  src/rough_theory.cpp
  src/statistics.cpp
  src/viscoelastic.cpp
)
target_include_directories(granmix_engine
  PUBLIC  ${CMAKE_CURRENT_SOURCE_DIR}/include
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(granmix_engine PUBLIC Eigen3::Eigen Threads::Threads PRIVATE granmix_warnings)
