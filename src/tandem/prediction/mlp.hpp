#pragma once
/// Small fully connected ReLU network (the f* of thesis eq. 5.8): hidden layers with ReLU,
/// a linear output layer. Trained offline with mini-batch Adam (Kingma & Ba 2015) on the mean
/// squared error; serialised as plain text with a header that the loader validates.

#include <cstdint>
#include <string>
#include <vector>

#include "tandem/core/config.hpp"
#include "tandem/core/types.hpp"

namespace tandem::prediction {

/// One affine layer y = W x + b (W: outputs × inputs).
struct DenseLayer {
  MatX weights;
  VecX bias;
};

/// Widest layer (inputs, hidden or outputs) a network may have: the `--hidden` limit of
/// train-predictor, far above what the S-ANN uses (9 → 64 → 30). Files declaring wider layers
/// are rejected before anything is allocated.
inline constexpr int kMaxLayerWidth = 4096;
/// Most layers a network may have.
inline constexpr int kMaxLayers = 64;

/// ReLU MLP. forward() and features() are allocation-free after construction.
class Mlp {
 public:
  Mlp() = default;
  /// sizes = {inputs, hidden..., outputs} (at least 2 entries, each ≥ 1); weights He-initialised
  /// from `seed`. Throws ConfigError for bad sizes.
  Mlp(const std::vector<int>& sizes, std::uint64_t seed);
  /// From given layers (checks that consecutive sizes match; throws ConfigError).
  explicit Mlp(std::vector<DenseLayer> layers);

  int inputs() const noexcept;
  int outputs() const noexcept;
  /// Width of the last hidden layer (the features of the output layer); inputs() if none.
  int feature_size() const noexcept;
  std::vector<int> sizes() const;
  const std::vector<DenseLayer>& layers() const noexcept { return layers_; }
  std::vector<DenseLayer>& layers() noexcept { return layers_; }

  /// Output for input `x` (size inputs()); writes into `y` (size outputs()). No allocation.
  void forward(const VecX& x, VecX& y) const noexcept;
  /// The input of the output layer, max(0, g(U, s)) of eq. 5.8 (size feature_size()).
  /// No allocation.
  const VecX& features(const VecX& x) const noexcept;

 private:
  void allocate_buffers();
  std::vector<DenseLayer> layers_;
  mutable std::vector<VecX> act_;  // activations of the hidden layers
};

/// Adam training settings.
struct TrainParams {
  int epochs = 200;
  int batch_size = 64;
  double learning_rate = 1e-3;
  double beta1 = 0.9;
  double beta2 = 0.999;
  double epsilon = 1e-8;
  double weight_decay = 0.0;         ///< L2 on the weights (not biases)
  double validation_fraction = 0.1;  ///< share of samples held out for the validation error
  std::uint64_t seed = 1;

  template <class V>
  void visit(V& v) {
    v("epochs", epochs, Range::closed(1, 100000));
    v("batch_size", batch_size, Range::closed(1, 1000000));
    v("learning_rate", learning_rate, Range::positive());
    v("beta1", beta1, Range::closed_open(0.0, 1.0));
    v("beta2", beta2, Range::closed_open(0.0, 1.0));
    v("epsilon", epsilon, Range::positive());
    v("weight_decay", weight_decay, Range::non_negative());
    v("validation_fraction", validation_fraction, Range::closed_open(0.0, 1.0));
  }
};

/// Training outcome: root mean squared error per output component, on the training and the
/// held-out samples (same units as the targets).
struct TrainResult {
  double train_rmse = 0.0;
  double validation_rmse = 0.0;
  int train_samples = 0;
  int validation_samples = 0;
  int epochs = 0;
};

/// Trains `net` on columns of `inputs` (inputs() × N) and `targets` (outputs() × N).
/// Throws ConfigError for mismatching sizes or non-finite data.
TrainResult train_mlp(Mlp& net, const MatX& inputs, const MatX& targets, const TrainParams& p);

/// Plain-text form: a header line "tandem-mlp 1", "layers <n>", then per layer
/// "dense <outputs> <inputs>" followed by the weights row by row and the bias, then "end".
/// Numbers are written with 17 significant digits (exact round trip).
std::string mlp_to_text(const Mlp& net);
/// Parses mlp_to_text() output; `name` stands for the file in messages. Validates the header,
/// the sizes (at most kMaxLayerWidth, and no more numbers than the text holds, checked before a
/// layer is allocated), the counts and that every number is finite; throws ConfigError otherwise.
Mlp mlp_from_text(const std::string& text, const std::string& name);

}  // namespace tandem::prediction
