// JointJumpGuard: small steps pass, a leap of one joint, NaN or a size mismatch is rejected.
#include <gtest/gtest.h>

#include <cmath>

#include "ik_svc/joint_jump_guard.hpp"

namespace egomi::ik {
namespace {

TEST(JointJumpGuardTest, AcceptsStepsUpToTheLimitAndRejectsLeaps) {
  const JointJumpGuard guard(0.3);
  const Eigen::VectorXd q_last = Eigen::VectorXd::LinSpaced(7, -1.0, 1.0);
  Eigen::VectorXd q = q_last;
  q.array() += 0.29;
  EXPECT_TRUE(guard.accept(q, q_last));
  q[4] = q_last[4] - 0.31;  // one joint flips to another branch
  EXPECT_FALSE(guard.accept(q, q_last));
  q = q_last;
  q[2] = std::nan("");
  EXPECT_FALSE(guard.accept(q, q_last));
  EXPECT_FALSE(guard.accept(Eigen::VectorXd::Zero(6), q_last));
}

}  // namespace
}  // namespace egomi::ik
