# tests of sim/geometry: one GoogleTest program. The exact oracle is CGAL's
# Boolean set operations in exact arithmetic (Epeck).
find_package(CGAL REQUIRED)

add_executable(test_geometry
  geometry_support.cpp
  overlap_cgal_test.cpp
  overlap_hard_cases_test.cpp
  overlap_symmetry_test.cpp
  overlap_hertz_test.cpp
  overlap_rate_test.cpp
  polygon_test.cpp
)
target_link_libraries(test_geometry PRIVATE polygran_sim GTest::gtest_main CGAL::CGAL)
target_compile_options(test_geometry PRIVATE ${POLYGRAN_WARNINGS})
# The prefix lets `ctest -R geometry` select this program's tests.
polygran_discover_tests(test_geometry TEST_PREFIX "geometry.")
