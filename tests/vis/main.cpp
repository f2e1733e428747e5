// test_vis: every test renders off screen. DISPLAY is removed before any test
// runs, so that a test can only pass without an X server.
#include <cstdlib>

#include <gtest/gtest.h>

int main(int argc, char** argv) {
  unsetenv("DISPLAY");
  unsetenv("WAYLAND_DISPLAY");
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
