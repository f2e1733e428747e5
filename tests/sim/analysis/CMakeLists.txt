# tests of sim/analysis
add_executable(test_analysis
  test_profile.cpp
  test_raggedness.cpp
  test_contacts.cpp
  test_persistence.cpp
  test_outflow.cpp
  test_output.cpp
  test_world_adapters.cpp
)
target_link_libraries(test_analysis PRIVATE polygran_sim GTest::gtest_main)
target_compile_options(test_analysis PRIVATE ${POLYGRAN_WARNINGS})
polygran_discover_tests(test_analysis)
