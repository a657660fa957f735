#pragma once
/// What the cell's drive lets the TCP's error to its reference be, from its set-point delay
/// (sim/position_servo.hpp); used by the walk-through playback and the coaching tracking checks.

#include "tandem/sim/position_servo.hpp"

namespace tandem::app {

struct TimedErrorBudget {
  double delay = 0;          ///< s, set-point to motion
  double lag_tolerance = 0;  ///< s, allowed difference of a fitted lag from `delay`
  double limit = 0;          ///< m, of the error measured as `speed` was (RMS or peak)
};

/// The TCP at time t is where the set-point commanded at t - d puts it, so at the reference's
/// time it is behind by about |v| d along the path: RMS error = v_rms d, peak error <= v_peak d.
/// The drive uses a set-point delay_cycles command periods after it arrives and holds it for one
/// period (on average half a period late; interpolating adds a whole period):
/// d = (delay_cycles + 1/2 [+ 1]) T_c. Its PID with velocity feed-forward has three integrators
/// in the loop, so it follows a constant acceleration without error; what is left grows with the
/// jerk, |q'''| / w^3 (w = 2 pi 15 Hz: 1.2e-6 s^3, about 0.07 mm at the 54 m/s^3 peak jerk of a
/// 1.2 m, 1.1 s minimum-jerk stroke). The lag may differ from d by one command period (the
/// hold's phase and the order of control and physics steps within a period), and the limit
/// gives that period too: limit = speed (d + T_c) + 0.1 mm. `speed` (m/s): the RMS speed for an
/// RMS limit, the peak speed for a peak one.
TimedErrorBudget timed_error_budget(const sim::ServoParams& sp, double speed);

}  // namespace tandem::app
