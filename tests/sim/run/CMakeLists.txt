add_executable(test_run
  test_config.cpp
  test_draining.cpp
  test_crater_end_to_end.cpp
)
target_link_libraries(test_run PRIVATE polygran_sim GTest::gtest_main)
target_compile_definitions(test_run PRIVATE POLYGRAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_compile_options(test_run PRIVATE ${POLYGRAN_WARNINGS})
polygran_discover_tests(test_run)
