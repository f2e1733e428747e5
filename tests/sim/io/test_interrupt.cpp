// The interrupt flag: SIGINT / SIGTERM set it instead of killing the process,
// and a second signal kills as usual.
#include <gtest/gtest.h>

#include <csignal>

#include "io/interrupt.h"

namespace polygran {
namespace {

TEST(Interrupt, SigintSetsTheFlagInsteadOfTerminating) {
  install_interrupt_handlers();
  clear_interrupt();
  EXPECT_FALSE(interrupt_requested());
  std::raise(SIGINT);
  EXPECT_TRUE(interrupt_requested());
  EXPECT_EQ(interrupt_signal(), SIGINT);
  clear_interrupt();
  EXPECT_FALSE(interrupt_requested());
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
}

TEST(Interrupt, SigtermSetsTheFlagInsteadOfTerminating) {
  install_interrupt_handlers();
  clear_interrupt();
  std::raise(SIGTERM);
  EXPECT_TRUE(interrupt_requested());
  EXPECT_EQ(interrupt_signal(), SIGTERM);
  clear_interrupt();
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
}

TEST(InterruptDeathTest, ASecondSignalTerminatesTheProcess) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  EXPECT_EXIT(
      {
        install_interrupt_handlers();
        std::raise(SIGINT);
        if (!interrupt_requested()) std::_Exit(2);
        std::raise(SIGINT);  // the handler was reset: default action
        std::_Exit(0);
      },
      ::testing::KilledBySignal(SIGINT), "");
}

}  // namespace
}  // namespace polygran
