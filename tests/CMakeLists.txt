# Tests mirror the source layout: tests/sim/<module> checks sim/<module>,
# tests/vis checks vis/, tests/apps runs the polygran program end to end. Every directory builds one GoogleTest program.
find_package(GTest REQUIRED)
include(GoogleTest)

add_subdirectory(sim)
add_subdirectory(apps)
if(POLYGRAN_BUILD_VIS)
  add_subdirectory(vis)
endif()
