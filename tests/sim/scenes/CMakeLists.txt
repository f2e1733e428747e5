add_executable(test_scenes
  test_filling.cpp
)
target_link_libraries(test_scenes PRIVATE polygran_sim GTest::gtest_main)
target_compile_options(test_scenes PRIVATE ${POLYGRAN_WARNINGS})
polygran_discover_tests(test_scenes)
