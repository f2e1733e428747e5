# Tests mirror the source layout: tests/sim/<module> checks sim/<module>,
# tests/vis checks vis/, tests/apps runs the polygran program end to end. Every directory builds one GoogleTest program.
find_package(GTest REQUIRED)
include(GoogleTest)

# Test programs are compiled at -O1 (after CMake's -O3, which it overrides):
# they spend their time in the libraries, built at -O3, and -O1 compiles
# them about a quarter faster.
add_compile_options($<$<CONFIG:Release>:-O1>)

# Registers the tests of one GoogleTest program, each run with
# OMP_WAIT_POLICY=PASSIVE. ctest runs two tests side by side on two cores,
# and a thread of a two-thread test that reaches one of libgomp's barriers
# first would spin there while the other test holds the core its partner
# needs (Threads/NeighbourSkin's two-thread case: 1.7 s alone, 38 s beside
# the crater ensemble). How a thread waits never changes a result.
#   polygran_discover_tests(target [TEST_PREFIX prefix] [PROPERTIES key value ...])
function(polygran_discover_tests target)
  cmake_parse_arguments(PARSE_ARGV 1 arg "" "TEST_PREFIX" "PROPERTIES")
  gtest_discover_tests(${target}
    TEST_PREFIX "${arg_TEST_PREFIX}"
    DISCOVERY_TIMEOUT 60
    PROPERTIES ENVIRONMENT "OMP_WAIT_POLICY=PASSIVE" ${arg_PROPERTIES})
endfunction()

add_subdirectory(sim)
add_subdirectory(apps)
if(POLYGRAN_BUILD_VIS)
  add_subdirectory(vis)
endif()
