#pragma once
/// The joint-angle columns q_1..q_n of a runner's log: run.mcap draws the robot's link capsules
/// from them (run_mcap.hpp); without them it can show the tip only.

#include <limits>
#include <string>
#include <vector>

#include "tandem/core/types.hpp"
#include "tandem/runtime/recorder.hpp"

namespace tandem::app {

/// Appends "q_1".."q_dof" to `columns`.
void append_joint_columns(std::vector<std::string>& columns, int dof);

/// Sets the current row's columns first..first+dof-1 to q (rad); NaN where q has no value.
/// Real-time safe.
inline void set_joint_columns(runtime::Recorder& log, std::size_t first, const JointVec& q, int dof) noexcept {
  for (int j = 0; j < dof; ++j)
    log.set(first + static_cast<std::size_t>(j), j < static_cast<int>(q.size()) ? q[j] : std::numeric_limits<double>::quiet_NaN());
}

}  // namespace tandem::app
