// PoleBalancingTask::trajectory: the states of the evaluated episode (what
// annevo report animates), the same episode runEpisode counts.
#include <gtest/gtest.h>

#include "tasks/cartpole.h"
#include "tasks/pole_balancing.h"

using tasks::CartPoleState;
using tasks::PoleBalancingTask;

TEST(PoleTrajectory, StartThenOneStateAfterEveryActionUpToTheFailure) {
  const PoleBalancingTask task(1, true, {});
  // No links: the output is 0, the cart is never pushed and the pole falls.
  const ann::RTNN idle(4, 1, ann::Activation::Linear);
  const std::uint64_t held = task.runEpisode(idle, task.startState(), 100000);
  const std::vector<CartPoleState> states = task.trajectory(idle, 100000);
  ASSERT_EQ(states.size(), held + 2);  // the start, the held actions, the failing one
  CartPoleState s = task.startState();
  for (std::size_t k = 1; k < states.size(); ++k) {
    tasks::cartPoleAct<1>(s, 0.0);
    EXPECT_EQ(states[k].x, s.x) << k;
    EXPECT_EQ(states[k].theta1, s.theta1) << k;
    EXPECT_EQ(tasks::cartPoleWithinBounds<1>(states[k]), k + 1 < states.size()) << k;
  }
  EXPECT_EQ(states.front().theta1, task.startState().theta1);
}

TEST(PoleTrajectory, StopsAtMaxStepsWhenTheNetBalances) {
  const PoleBalancingTask task(1, true, {});
  // A controller pushing towards the lean: theta1 and theta1Dot feed the output.
  ann::RTNN net(4, 1, ann::Activation::Linear);
  net.addLink(2, 4, 20.0);
  net.addLink(3, 4, 2.0);
  net.addLink(0, 4, 0.5);
  net.addLink(1, 4, 1.0);
  const std::uint64_t held = task.runEpisode(net, task.startState(), 500);
  const std::vector<CartPoleState> states = task.trajectory(net, 500);
  EXPECT_EQ(states.size(), held == 500 ? 501u : held + 2);
}
