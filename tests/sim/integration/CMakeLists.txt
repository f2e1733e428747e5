add_executable(test_integration
  test_velocity_verlet.cpp
)
target_link_libraries(test_integration PRIVATE polygran_sim GTest::gtest_main)
target_compile_options(test_integration PRIVATE ${POLYGRAN_WARNINGS})
polygran_discover_tests(test_integration)
