add_executable(test_core
  test_world.cpp
)
target_link_libraries(test_core PRIVATE polygran_sim GTest::gtest_main)
target_compile_options(test_core PRIVATE ${POLYGRAN_WARNINGS})
polygran_discover_tests(test_core)
