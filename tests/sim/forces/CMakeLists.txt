add_executable(test_forces
  test_force_law.cpp
  test_collisions.cpp
  test_friction_and_cohesion.cpp
  test_rocking.cpp
  test_force_point.cpp
)
target_link_libraries(test_forces PRIVATE polygran_sim GTest::gtest_main)
target_compile_options(test_forces PRIVATE ${POLYGRAN_WARNINGS})
polygran_discover_tests(test_forces)
