# sources of sim/analysis (target_sources on polygran_sim): the measurements
# of the draining crater (issue 4).
target_sources(polygran_sim PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/inputs.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/histogram.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/profile.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/raggedness.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/contacts.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/persistence.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/outflow.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/output.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/crater.cpp
)
# analysis/output.h includes nlohmann/json.hpp: users of the library need it too.
target_link_libraries(polygran_sim PUBLIC nlohmann_json::nlohmann_json)
