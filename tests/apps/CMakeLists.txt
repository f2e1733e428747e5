add_executable(test_cli test_cli.cpp)
target_link_libraries(test_cli PRIVATE GTest::gtest_main)
target_compile_definitions(test_cli PRIVATE POLYGRAN_EXE="$<TARGET_FILE:polygran>"
                                            POLYGRAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                            POLYGRAN_WITH_VIS=$<BOOL:${POLYGRAN_BUILD_VIS}>)
target_compile_options(test_cli PRIVATE ${POLYGRAN_WARNINGS})
add_dependencies(test_cli polygran)
polygran_discover_tests(test_cli)
