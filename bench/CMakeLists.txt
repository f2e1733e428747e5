# Google Benchmark programs. They are run by hand, never by ctest:
#   bench_overlap --benchmark_counters_tabular=true
#   bench_step --benchmark_counters_tabular=true
#   bench_output --particles 10000 --frames 100
find_package(benchmark REQUIRED)

add_executable(bench_overlap bench_overlap.cpp)
target_link_libraries(bench_overlap PRIVATE polygran_sim benchmark::benchmark)
target_compile_options(bench_overlap PRIVATE ${POLYGRAN_WARNINGS})

# Fraction of run time spent writing the VTK series (a plain timing program).
add_executable(bench_output bench_output.cpp)
target_link_libraries(bench_output PRIVATE polygran_sim)
target_compile_options(bench_output PRIVATE ${POLYGRAN_WARNINGS})

# Whole steps on settled piles: particle-steps per second (bench/lammps/ compares with LAMMPS).
add_executable(bench_step bench_step.cpp)
target_link_libraries(bench_step PRIVATE polygran_sim benchmark::benchmark)
target_compile_options(bench_step PRIVATE ${POLYGRAN_WARNINGS})
