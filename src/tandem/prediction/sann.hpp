#pragma once
/// Semi-adaptable neural network (S-ANN; Cheng & Tomizuka, thesis ref. [23]; eq. 5.7–5.13):
/// an MLP trained offline maps the N past hand positions to the M future ones; online, only
/// the output layer θ is adapted by recursive least squares with forgetting (RLS-PAA), with
/// the error computed against the points as they arrive (table 5.1).
///
/// Normalisation (our choice, the thesis does not say): every input and output position is
/// taken relative to the current (newest) point x_k and divided by `position_scale`:
///   input  s = [(x_{k−N+1} − x_k), ..., (x_{k−1} − x_k), (x_k − x_k)] / scale   (3N, oldest first)
///   output χ = [(x_{k+1} − x_k), ..., (x_{k+M} − x_k)] / scale                  (3M)
/// so the network is translation invariant and works anywhere in the cell. The last input
/// triple is identically zero; it is kept so that the layout is the thesis's 9 → 30.
///
/// RLS-PAA with vector outputs (eq. 5.12–5.13, see dev-notes): Φ_k = I_{3M} ⊗ φ_kᵀ with φ_k the
/// last hidden layer plus a constant 1 (the output bias). With F_0 = f_0 I the gain stays
/// F_k = I_{3M} ⊗ P_k, so one (n_h+1)² matrix P serves all 3M outputs:
///   e = χ − Wᵀφ,  g = P φ / (λ1 + λ2 φᵀ P φ),  W ← W + g eᵀ,  P ← (P − λ2 g (Pφ)ᵀ) / λ1
/// This is eq. 5.12 with F_{k+1} (the usual RLS ordering; with F_k as printed and a large F_0
/// the update has no normalisation and diverges). To avoid covariance wind-up when the
/// features carry little new information, forgetting (the 1/λ1) is suspended while
/// trace(P) exceeds `max_gain_trace`.

#include <cstdint>
#include <string>
#include <vector>

#include "tandem/core/config.hpp"
#include "tandem/core/types.hpp"
#include "tandem/prediction/mlp.hpp"

namespace tandem::prediction {

/// A trained predictor network and the data layout it was trained for.
struct SannModel {
  int past_points = 3;                ///< N, past positions in the input (thesis: 3)
  int future_points = 10;             ///< M, predicted positions (thesis: 10)
  double sample_period = 1.0 / 30.0;  ///< s, spacing of the positions (tracker period)
  double position_scale = 0.1;        ///< m, divides the relative positions
  Mlp mlp;                            ///< 3N → ... → 3M
};

/// Text form: "tandem-sann 1", "past_points N", "future_points M", "sample_period T",
/// "position_scale s", then the MLP (mlp_to_text).
std::string sann_to_text(const SannModel& m);
/// Parses and validates sann_to_text() output (sizes must agree with N and M); `name` stands
/// for the file in messages; throws ConfigError.
SannModel sann_from_text(const std::string& text, const std::string& name);

/// Network input for N past points (oldest first, the last is the current point). No allocation
/// when `out` already has size 3N.
void sann_input(const Vec3* past, int n, double scale, VecX& out) noexcept;

/// Training windows from tracks of consecutive, equally spaced positions: every window of N
/// past + M future points that lies inside one track gives one column.
struct SannTrainingSet {
  MatX inputs;   ///< 3N × samples
  MatX targets;  ///< 3M × samples
};
SannTrainingSet make_training_set(const std::vector<std::vector<Vec3>>& tracks, int past_points,
                                  int future_points, double position_scale);

/// Offline training of a model: MLP {3N, hidden..., 3M} with Adam on the windows of `tracks`.
struct SannTrainParams {
  int past_points = 3;
  int future_points = 10;
  double sample_period = 1.0 / 30.0;
  double position_scale = 0.1;
  std::vector<int> hidden{64};  ///< hidden layer widths
  TrainParams train;
};
SannModel train_sann(const std::vector<std::vector<Vec3>>& tracks, const SannTrainParams& p,
                     TrainResult* result = nullptr);

/// RLS-PAA settings (eq. 5.13). Defaults: least squares with slow forgetting (case 2 of
/// sec. 5.3.2) and a small initial gain, chosen on simulated people (docs/prediction.md).
struct RlsPaaParams {
  bool enabled = true;     ///< false: the offline network, never adapted
  double lambda1 = 0.999;  ///< forgetting factor, (0, 1]
  double lambda2 = 1.0;    ///< gain weight, [0, 2]; 0 gives a constant gain
  /// f_0: F_0 = f_0 I. The largest of 0.001–0.1 that did not make the predictions of people
  /// like the training people worse (chosen on a validation set, docs/prediction.md).
  double initial_gain = 0.003;
  double max_gain_trace = 1e3;  ///< forgetting suspended above this trace(P)
  /// When a movement's adaptation steps are applied. The thesis adapts during the movement
  /// (table 5.1); ours by default: after the movement has ended, so that each movement is
  /// predicted with what was learnt from the earlier ones. Measured (docs/prediction.md): the
  /// steps from a movement's own early part made its later predictions worse.
  bool between_movements = true;
  /// Deferred steps applied per tracker frame while the hand rests (each ~6 µs with 64 hidden
  /// units on the reference machine: keep steps × cost within the frame budget).
  int steps_per_frame = 4;
  int pending_windows = 150;  ///< deferred steps kept (5 s at 30 Hz); beyond, the oldest go

  template <class V>
  void visit(V& v) {
    v("enabled", enabled);
    v("lambda1", lambda1, Range::open_closed(0.0, 1.0));
    v("lambda2", lambda2, Range::closed(0.0, 2.0));
    v("initial_gain", initial_gain, Range::positive());
    v("max_gain_trace", max_gain_trace, Range::positive());
    v("between_movements", between_movements);
    v("steps_per_frame", steps_per_frame, Range::closed(1, 64));
    v("pending_windows", pending_windows, Range::closed(1, 100000));
  }
};

/// The online part: features, prediction and adaptation of the output layer. Real-time safe
/// (buffers sized at construction).
class SemiAdaptiveNet {
 public:
  /// Copies the model; throws ConfigError if its MLP does not map 3N → 3M or `p` is invalid.
  SemiAdaptiveNet(const SannModel& model, const RlsPaaParams& p);

  /// Back to the offline output layer and F_0.
  void reset() noexcept;

  int past_points() const noexcept { return model_.past_points; }
  int future_points() const noexcept { return model_.future_points; }
  /// Size of φ (last hidden width + 1 for the bias).
  int feature_size() const noexcept { return static_cast<int>(W_.rows()); }
  const SannModel& model() const noexcept { return model_; }

  /// φ for the N past points (oldest first; the last is the current point) into `phi`
  /// (size feature_size()). No allocation.
  void features(const Vec3* past, VecX& phi) const noexcept;
  /// a priori prediction χ̂(k+1|k) = Φ θ̂ (eq. 5.10) of the M future positions (absolute, m)
  /// from φ and the current point. No allocation.
  void predict(const VecX& phi, const Vec3& current, Vec3* future) const noexcept;
  /// One RLS-PAA step (eq. 5.12–5.13) with φ computed at the step whose current point was
  /// `base`, once the M positions that followed it (`actual`, oldest first) have arrived.
  /// Does nothing when disabled or for non-finite data. No allocation.
  void adapt(const VecX& phi, const Vec3& base, const Vec3* actual) noexcept;

  /// Number of adapt() steps applied since reset().
  long adaptations() const noexcept { return adaptations_; }
  /// Current output layer (feature_size() × 3M, last row the bias).
  const MatX& output_layer() const noexcept { return W_; }
  const RlsPaaParams& params() const noexcept { return p_; }

 private:
  SannModel model_;
  RlsPaaParams p_;
  MatX W0_, W_;  // (n_h + 1) × 3M: θ as a matrix, column j = weights of output j
  MatX P_;       // (n_h + 1)²
  mutable VecX in_;
  VecX Pphi_, err_, target_;
  mutable VecX out_;
  long adaptations_ = 0;
};

}  // namespace tandem::prediction
