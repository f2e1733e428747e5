# sources of sim/io (target_sources on polygran_sim): the VTK time series,
# checkpoints and the interrupt flag. Data-model and XML I/O modules of VTK
# only: sim/ links no rendering module.
find_package(ZLIB REQUIRED)
target_sources(polygran_sim PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/atomic_file.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/checkpoint.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/frame_reader.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/interrupt.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/vtk_series.cpp
)
target_link_libraries(polygran_sim PUBLIC
  VTK::CommonCore VTK::CommonDataModel VTK::IOCore VTK::IOXML ZLIB::ZLIB)
