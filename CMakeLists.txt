cmake_minimum_required(VERSION 3.20)
project(polygran VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(POLYGRAN_BUILD_TESTS "Build the GoogleTest suite" ON)
option(POLYGRAN_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(POLYGRAN_BUILD_VIS "Build the off-screen rendering layer (VTK + OSMesa)" ON)

find_package(OpenMP REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
# Debian's VTK CMake package refers to MPI::MPI_C: MPI must be found first.
find_package(MPI REQUIRED COMPONENTS C)
find_package(VTK REQUIRED COMPONENTS
  CommonCore CommonDataModel IOXML IOCore
  OPTIONAL_COMPONENTS RenderingCore RenderingOpenGL2 RenderingFreeType
  RenderingAnnotation InteractionStyle ChartsCore ViewsContext2D RenderingContextOpenGL2
  IOImage ImagingCore)
find_package(tomlplusplus REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)

set(POLYGRAN_WARNINGS -Wall -Wextra -Wpedantic)

add_subdirectory(sim)
if(POLYGRAN_BUILD_VIS)
  add_subdirectory(vis)
endif()
add_subdirectory(apps)

if(POLYGRAN_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(POLYGRAN_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
