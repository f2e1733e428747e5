# tests of vis/: one GoogleTest program. Every test renders off screen with
# DISPLAY unset (main.cpp). Image tests compare with data/baselines/*.png
# (see image_compare.h; POLYGRAN_UPDATE_BASELINES=1 rewrites them) and write
# failing images into image-output/ of this build folder.
add_executable(test_vis
  main.cpp
  fixtures.cpp
  image_compare.cpp
  test_offscreen.cpp
  test_scenes.cpp
  test_plots.cpp
  test_animation.cpp
)
target_link_libraries(test_vis PRIVATE polygran_vis GTest::gtest)
target_compile_options(test_vis PRIVATE ${POLYGRAN_WARNINGS})
target_compile_definitions(test_vis PRIVATE
  POLYGRAN_BASELINE_DIR="${PROJECT_SOURCE_DIR}/data/baselines"
  POLYGRAN_TEST_OUTPUT_DIR="${CMAKE_CURRENT_BINARY_DIR}/image-output")
polygran_discover_tests(test_vis)
