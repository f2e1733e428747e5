# The DEM core, its files and its measurements. It links VTK's data-model and
# XML I/O modules only: no rendering.
find_package(ZLIB REQUIRED)
add_library(polygran_sim STATIC
  geometry/polygon.cpp
  geometry/overlap.cpp
  contacts/linked_cells.cpp
  contacts/neighbour_list.cpp
  forces/contact_force.cpp
  core/world.cpp
  core/state_hash.cpp
  io/atomic_file.cpp
  io/checkpoint.cpp
  io/interrupt.cpp
  io/vtk_series.cpp
  analysis/inputs.cpp
  analysis/histogram.cpp
  analysis/profile.cpp
  analysis/raggedness.cpp
  analysis/contacts.cpp
  analysis/persistence.cpp
  analysis/outflow.cpp
  analysis/output.cpp
  analysis/crater.cpp
  analysis/frame_reader.cpp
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
# analysis/output.h includes nlohmann/json.hpp: users of the library need it too.
target_link_libraries(polygran_sim PUBLIC
  Eigen3::Eigen OpenMP::OpenMP_CXX tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json
  VTK::CommonCore VTK::CommonDataModel VTK::IOCore VTK::IOXML ZLIB::ZLIB)
target_compile_options(polygran_sim PRIVATE ${POLYGRAN_WARNINGS})
