// The interrupt flag: SIGINT / SIGTERM set it instead of killing the process;
// a second signal within kRepeatWindow is the same request, a later one kills
// as usual.
#include <gtest/gtest.h>

#include <csignal>
#include <ctime>
#include <string>

#include "io/interrupt.h"

namespace polygran {
namespace {

class Interrupt : public ::testing::TestWithParam<int> {};

TEST_P(Interrupt, TheSignalSetsTheFlagInsteadOfTerminating) {
  const int signal = GetParam();
  install_interrupt_handlers();
  clear_interrupt();
  EXPECT_FALSE(interrupt_requested());
  std::raise(signal);
  EXPECT_TRUE(interrupt_requested());
  EXPECT_EQ(interrupt_signal(), signal);
  clear_interrupt();
  EXPECT_FALSE(interrupt_requested());
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
}

INSTANTIATE_TEST_SUITE_P(Signals, Interrupt, ::testing::Values(SIGINT, SIGTERM),
                         [](const ::testing::TestParamInfo<int>& i) {
                           return i.param == SIGINT ? std::string("Sigint") : std::string("Sigterm");
                         });

TEST(InterruptDeathTest, ASecondSignalAfterTheRepeatWindowTerminatesTheProcess) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  EXPECT_EXIT(
      {
        install_interrupt_handlers();
        std::raise(SIGINT);
        if (!interrupt_requested()) std::_Exit(2);
        timespec wait{};
        wait.tv_sec = static_cast<time_t>(kRepeatWindow) + 1;
        nanosleep(&wait, nullptr);
        std::raise(SIGINT);  // a new request: the default action
        std::_Exit(0);
      },
      ::testing::KilledBySignal(SIGINT), "");
}

// GNU timeout signals the program and then its process group: the same
// request twice within microseconds, which must not kill the run before it
// has written its checkpoint.
TEST(InterruptDeathTest, TheSameRequestDeliveredTwiceAtOnceOnlySetsTheFlag) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  EXPECT_EXIT(
      {
        install_interrupt_handlers();
        std::raise(SIGINT);
        std::raise(SIGINT);
        std::raise(SIGTERM);
        std::_Exit(interrupt_requested() && interrupt_signal() == SIGINT ? 0 : 2);
      },
      ::testing::ExitedWithCode(0), "");
}

}  // namespace
}  // namespace polygran
