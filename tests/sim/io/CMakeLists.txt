# tests of sim/io: one GoogleTest program, test_io, plus the helper program
# that the killed-run test spawns and kills.
add_executable(io_pile_runner io_pile_runner.cpp)
target_link_libraries(io_pile_runner PRIVATE polygran_sim nlohmann_json::nlohmann_json)
target_compile_options(io_pile_runner PRIVATE ${POLYGRAN_WARNINGS})

add_executable(test_io
  test_atomic_file.cpp
  test_checkpoint.cpp
  test_interrupt.cpp
  test_killed_run.cpp
  test_vtk_series.cpp
)
target_link_libraries(test_io PRIVATE polygran_sim GTest::gtest_main)
target_compile_options(test_io PRIVATE ${POLYGRAN_WARNINGS})
target_compile_definitions(test_io PRIVATE
  POLYGRAN_IO_PILE_RUNNER="$<TARGET_FILE:io_pile_runner>")
add_dependencies(test_io io_pile_runner)
polygran_discover_tests(test_io PROPERTIES TIMEOUT 600)
