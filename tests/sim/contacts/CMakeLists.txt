add_executable(test_contacts
  test_broad_phase.cpp
)
target_link_libraries(test_contacts PRIVATE polygran_sim GTest::gtest_main)
target_compile_options(test_contacts PRIVATE ${POLYGRAN_WARNINGS})
polygran_discover_tests(test_contacts)
