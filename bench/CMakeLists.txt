# Google Benchmark programs. They are run by hand, never by ctest:
#   bench_overlap --benchmark_counters_tabular=true
find_package(benchmark REQUIRED)

add_executable(bench_overlap bench_overlap.cpp)
target_link_libraries(bench_overlap PRIVATE polygran_sim benchmark::benchmark)
target_compile_options(bench_overlap PRIVATE ${POLYGRAN_WARNINGS})

# The other programs in bench/ (their authors own the sources; they need only
# the simulation library). Declared here because this is bench/'s one
# CMakeLists.txt; guarded so that a file not yet in the tree is no error.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench_output.cpp)
  add_executable(bench_output bench_output.cpp)
  target_link_libraries(bench_output PRIVATE polygran_sim)
  target_compile_options(bench_output PRIVATE ${POLYGRAN_WARNINGS})
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench_step.cpp)
  add_executable(bench_step bench_step.cpp)
  target_link_libraries(bench_step PRIVATE polygran_sim benchmark::benchmark)
  target_compile_options(bench_step PRIVATE ${POLYGRAN_WARNINGS})
endif()
