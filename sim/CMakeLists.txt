# The DEM core. It links VTK's data-model and XML I/O modules only: no rendering.
add_library(polygran_sim STATIC
  geometry/polygon.cpp
  geometry/overlap.cpp
  contacts/linked_cells.cpp
  contacts/neighbour_list.cpp
  forces/contact_force.cpp
  core/world.cpp
  core/state_hash.cpp
  scenes/filling.cpp
  scenes/crater.cpp
  scenes/draining.cpp
  scenes/hopper.cpp
  run/config.cpp
  run/experiment.cpp
  run/runner.cpp
  run/analyze.cpp
  run/sweep.cpp
)
target_include_directories(polygran_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(polygran_sim PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json)
target_compile_options(polygran_sim PRIVATE ${POLYGRAN_WARNINGS})

# The measurements of the draining crater and the VTK time series / checkpoints
# list their own sources.
add_subdirectory(analysis)
add_subdirectory(io)
