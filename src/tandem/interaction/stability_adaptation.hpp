#pragma once
/// Keeps an admittance loop stable when the operator stiffens the arm (thesis ch. 3): one call
/// per control period decides the admittance inertia M and damping D for the next period.
///
/// Methods (`method`):
///  - `none`: M(0), D(0) throughout (ψ is still computed, for logs and threshold tuning);
///  - `passive`: the thesis's method, ψ of eq. 3.8 with debouncing, Algorithm 1 (eq. 3.33-3.39)
///    paid from the energy tank (eq. 3.14-3.19): passivity-preserving;
///  - `vibration_index`: the time-domain baseline of thesis ref. [18] on the measured velocity;
///  - `fft_index`: the frequency-domain baseline of thesis ref. [26] on the contact force.
/// The baselines change M and D directly (no tank): they are what the thesis compares against.
///
/// M(0), D(0) are the admittance's; the adaptation's ε is the index's threshold.

#include <string>

#include "tandem/interaction/fft_instability_index.hpp"
#include "tandem/interaction/inertia_adaptation.hpp"
#include "tandem/interaction/oscillation_index.hpp"
#include "tandem/interaction/vibration_index.hpp"

namespace tandem::interaction {

enum class StabilityMethod : std::uint8_t { none, passive, vibration_index, fft_index };

struct StabilityParams {
  std::string method = "none";  ///< none | passive | vibration_index | fft_index
  OscillationIndexParams index;
  InertiaAdaptationParams adaptation;  ///< Algorithm 1 (method passive)
  VibrationIndexParams vibration;      ///< thesis ref. [18] (method vibration_index)
  FftIndexParams fft;                  ///< thesis ref. [26] (method fft_index)

  template <class V>
  void visit(V& v) {
    v("method", method, {"none", "passive", "vibration_index", "fft_index"});
    v.section("index", index);
    v.section("adaptation", adaptation);
    v.section("vibration", vibration);
    v.section("fft", fft);
  }
  StabilityMethod parsed_method() const;  ///< throws ConfigError for an unknown name
};

/// What the loop measured this period. All vectors [linear; angular], world frame, TCP.
struct StabilityInput {
  Vec6 setpoint_velocity{Vec6::Zero()};      ///< x̄̇ of the admittance [m/s; rad/s]
  Vec6 setpoint_acceleration{Vec6::Zero()};  ///< x̄̈ [m/s²; rad/s²]
  Vec6 measured_velocity{Vec6::Zero()};      ///< ẋ of the robot (estimated) [m/s; rad/s]
  Vec6 measured_acceleration{Vec6::Zero()};  ///< ẍ [m/s²; rad/s²]
  Vec6 velocity_bound{Vec6::Ones()};         ///< Ẋ(q) of eq. 3.1
  Vec6 acceleration_bound{Vec6::Ones()};     ///< Ẍ(q) of eq. 3.2
  Vec6 contact_wrench{Vec6::Zero()};         ///< F of the admittance [N; N·m] (fft_index)
  Vec6 axes_enabled{Vec6::Ones()};           ///< 1 for the admittance DOFs that move
  double dt = 0.001;                         ///< s
};

struct StabilityOutput {
  Vec6 inertia{Vec6::Zero()};  ///< M for the next period
  Vec6 damping{Vec6::Zero()};  ///< D for the next period
  double psi = 0.0;            ///< ψ of eq. 3.8 (every method)
  double psi_velocity = 0.0;     ///< ‖R_d ẋ̂‖ alone (diagnostics: which error drives ψ)
  double psi_acceleration = 0.0; ///< ‖ẍ̂‖ alone
  bool detected = false;       ///< debounced ψ > ε
  bool adapted = false;        ///< passive: an inertia increase was applied this period
  double tank_energy = 0.0;    ///< passive: T (J); other methods: 0
  double tank_stored = 0.0;    ///< passive: J stored into the tank this period
  double tank_drawn = 0.0;     ///< passive: J drawn from the tank this period
  bool tank_limited = false;   ///< passive: the planned draw came back `limited`
  bool step_scaled = false;    ///< passive: an increase was scaled (velocity above X̄)
  double baseline_index = 0.0; ///< largest vibration (m/s²) or instability (N) index over the DOFs
};

class StabilityAdaptation {
 public:
  /// M(0), D(0) of the admittance. Validates; throws ConfigError. Allocates the baselines' windows.
  StabilityAdaptation(const StabilityParams& p, const Vec6& inertia0, const Vec6& damping0);
  void reset() noexcept;
  /// One period. invalid_input for NaN/Inf (M, D unchanged, ψ = 0).
  Status update(const StabilityInput& in, StabilityOutput& out) noexcept;
  /// The current M, D, flag and tank energy without a new sample (ψ = 0): for periods in which
  /// the loop holds (not guiding).
  void current(StabilityOutput& out) const noexcept;
  StabilityMethod method() const noexcept { return method_; }
  /// Inertia increases applied so far (passive), or periods the baseline raised M (others).
  long adaptations() const noexcept;
  const StabilityParams& params() const noexcept { return p_; }
  /// Passive method: the tank pays `energy` (J) injected outside the admittance port (see
  /// InertiaAdaptation::charge) and `out` (this period's output) is brought up to date (T, drawn,
  /// limited). Other methods have no tank: nothing is paid, `out` unchanged, returns limited if
  /// energy > 0. Real-time safe.
  Status charge(double energy, StabilityOutput& out) noexcept;
  /// The passive method's Algorithm 1 (its tank, and counts of scaled steps and limited draws).
  const InertiaAdaptation& inertia_adaptation() const noexcept { return adaptation_; }

 private:
  StabilityParams p_;
  StabilityMethod method_;
  Vec6 inertia0_, damping0_;
  OscillationIndex index_;
  InertiaAdaptation adaptation_;
  VibrationIndex vibration_;
  FftInstabilityIndex fft_;
  Vec6 inertia_, damping_;
  long baseline_raises_ = 0;
  bool raised_ = false;
};

}  // namespace tandem::interaction
