#include "tandem/prediction/mlp.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <numeric>
#include <random>
#include <sstream>

#include <fmt/format.h>

namespace tandem::prediction {

Mlp::Mlp(const std::vector<int>& sizes, std::uint64_t seed) {
  if (sizes.size() < 2)
    throw ConfigError("Mlp", "sizes", std::to_string(sizes.size()) + " entries",
                      "inputs, hidden sizes..., outputs (at least 2 entries)");
  for (int s : sizes)
    if (s < 1 || s > kMaxLayerWidth)
      throw ConfigError("Mlp", "sizes", std::to_string(s),
                        fmt::format("layer sizes in [1, {}]", kMaxLayerWidth));
  std::mt19937_64 rng(seed);
  for (std::size_t l = 0; l + 1 < sizes.size(); ++l) {
    const int in = sizes[l], out = sizes[l + 1];
    // He initialisation for ReLU inputs (He et al. 2015); Glorot-like scale for the output.
    std::normal_distribution<double> n(0.0, std::sqrt((l + 2 < sizes.size() ? 2.0 : 1.0) / in));
    DenseLayer L{MatX(out, in), VecX::Zero(out)};
    for (int i = 0; i < out; ++i)
      for (int j = 0; j < in; ++j) L.weights(i, j) = n(rng);
    layers_.push_back(std::move(L));
  }
  allocate_buffers();
}

Mlp::Mlp(std::vector<DenseLayer> layers) : layers_(std::move(layers)) {
  if (layers_.empty()) throw ConfigError("Mlp", "layers", "0", "at least one layer");
  for (std::size_t l = 0; l < layers_.size(); ++l) {
    const auto& L = layers_[l];
    if (L.weights.rows() != L.bias.size() || L.weights.rows() < 1 || L.weights.cols() < 1)
      throw ConfigError("Mlp", fmt::format("layer {}", l), "bias/weights size mismatch",
                        "bias of the size of the weight rows");
    if (l > 0 && L.weights.cols() != layers_[l - 1].weights.rows())
      throw ConfigError(
          "Mlp", fmt::format("layer {}", l), fmt::format("{} inputs", L.weights.cols()),
          fmt::format("{} inputs (outputs of layer {})", layers_[l - 1].weights.rows(), l - 1));
    if (!L.weights.allFinite() || !L.bias.allFinite())
      throw ConfigError("Mlp", fmt::format("layer {}", l), "non-finite", "finite weights");
  }
  allocate_buffers();
}

void Mlp::allocate_buffers() {
  act_.clear();
  for (std::size_t l = 0; l + 1 < layers_.size(); ++l)
    act_.push_back(VecX::Zero(layers_[l].weights.rows()));
}

int Mlp::inputs() const noexcept {
  return layers_.empty() ? 0 : static_cast<int>(layers_.front().weights.cols());
}
int Mlp::outputs() const noexcept {
  return layers_.empty() ? 0 : static_cast<int>(layers_.back().weights.rows());
}
int Mlp::feature_size() const noexcept {
  return layers_.empty() ? 0 : static_cast<int>(layers_.back().weights.cols());
}
std::vector<int> Mlp::sizes() const {
  std::vector<int> s;
  if (layers_.empty()) return s;
  s.push_back(inputs());
  for (const auto& L : layers_) s.push_back(static_cast<int>(L.weights.rows()));
  return s;
}

const VecX& Mlp::features(const VecX& x) const noexcept {
  const VecX* in = &x;
  for (std::size_t l = 0; l + 1 < layers_.size(); ++l) {
    VecX& a = act_[l];
    a.noalias() = layers_[l].weights * *in;
    a += layers_[l].bias;
    a = a.cwiseMax(0.0);
    in = &a;
  }
  return *in;
}

void Mlp::forward(const VecX& x, VecX& y) const noexcept {
  const VecX& f = features(x);
  y.noalias() = layers_.back().weights * f;
  y += layers_.back().bias;
}

TrainResult train_mlp(Mlp& net, const MatX& inputs, const MatX& targets, const TrainParams& p) {
  validate_params(p, "TrainParams");
  if (inputs.cols() != targets.cols() || inputs.rows() != net.inputs() ||
      targets.rows() != net.outputs() || inputs.cols() < 2)
    throw ConfigError(
        "training data", "size",
        fmt::format("{}x{} inputs, {}x{} targets", inputs.rows(), inputs.cols(), targets.rows(),
                    targets.cols()),
        fmt::format("{} x N inputs and {} x N targets, N ≥ 2", net.inputs(), net.outputs()));
  if (!inputs.allFinite() || !targets.allFinite())
    throw ConfigError("training data", "values", "non-finite", "finite numbers");

  const int N = static_cast<int>(inputs.cols());
  std::mt19937_64 rng(p.seed);
  std::vector<int> idx(static_cast<std::size_t>(N));
  std::iota(idx.begin(), idx.end(), 0);
  std::shuffle(idx.begin(), idx.end(), rng);
  const int n_val = std::min(N - 1, static_cast<int>(std::floor(p.validation_fraction * N)));
  const int n_train = N - n_val;
  std::vector<int> train(idx.begin(), idx.begin() + n_train), val(idx.begin() + n_train, idx.end());

  auto& layers = net.layers();
  const std::size_t L = layers.size();
  std::vector<MatX> mW(L), vW(L), gW(L);
  std::vector<VecX> mb(L), vb(L), gb(L);
  for (std::size_t l = 0; l < L; ++l) {
    mW[l] = vW[l] = gW[l] = MatX::Zero(layers[l].weights.rows(), layers[l].weights.cols());
    mb[l] = vb[l] = gb[l] = VecX::Zero(layers[l].bias.size());
  }
  std::vector<MatX> A(L + 1);  // activations per layer, batch in columns
  std::vector<MatX> Z(L);
  auto forward_batch = [&](const std::vector<int>& cols, int from, int count) {
    A[0].resize(inputs.rows(), count);
    for (int c = 0; c < count; ++c)
      A[0].col(c) = inputs.col(cols[static_cast<std::size_t>(from + c)]);
    for (std::size_t l = 0; l < L; ++l) {
      Z[l] = layers[l].weights * A[l];
      Z[l].colwise() += layers[l].bias;
      A[l + 1] = l + 1 < L ? MatX(Z[l].cwiseMax(0.0)) : Z[l];
    }
  };
  auto rmse_of = [&](const std::vector<int>& cols) {
    if (cols.empty()) return 0.0;
    double se = 0.0;
    for (int from = 0; from < static_cast<int>(cols.size()); from += 1024) {
      const int count = std::min(1024, static_cast<int>(cols.size()) - from);
      forward_batch(cols, from, count);
      for (int c = 0; c < count; ++c)
        se += (A[L].col(c) - targets.col(cols[static_cast<std::size_t>(from + c)])).squaredNorm();
    }
    return std::sqrt(se / (static_cast<double>(cols.size()) * targets.rows()));
  };

  long step = 0;
  for (int epoch = 0; epoch < p.epochs; ++epoch) {
    std::shuffle(train.begin(), train.end(), rng);
    for (int from = 0; from < n_train; from += p.batch_size) {
      const int count = std::min(p.batch_size, n_train - from);
      forward_batch(train, from, count);
      MatX T(targets.rows(), count);
      for (int c = 0; c < count; ++c)
        T.col(c) = targets.col(train[static_cast<std::size_t>(from + c)]);
      // d(mean squared error)/d(output): 2 (y − t) / (count · outputs).
      MatX delta = (A[L] - T) * (2.0 / (static_cast<double>(count) * targets.rows()));
      for (std::size_t l = L; l-- > 0;) {
        gW[l].noalias() = delta * A[l].transpose();
        gb[l] = delta.rowwise().sum();
        if (p.weight_decay > 0.0) gW[l] += 2.0 * p.weight_decay * layers[l].weights;
        if (l > 0) {
          MatX back = layers[l].weights.transpose() * delta;
          delta = back.cwiseProduct((Z[l - 1].array() > 0.0).cast<double>().matrix());
        }
      }
      ++step;
      const double c1 = 1.0 - std::pow(p.beta1, static_cast<double>(step));
      const double c2 = 1.0 - std::pow(p.beta2, static_cast<double>(step));
      for (std::size_t l = 0; l < L; ++l) {
        mW[l] = p.beta1 * mW[l] + (1.0 - p.beta1) * gW[l];
        vW[l] = p.beta2 * vW[l] + (1.0 - p.beta2) * gW[l].cwiseAbs2();
        mb[l] = p.beta1 * mb[l] + (1.0 - p.beta1) * gb[l];
        vb[l] = p.beta2 * vb[l] + (1.0 - p.beta2) * gb[l].cwiseAbs2();
        layers[l].weights.array() -=
            p.learning_rate * (mW[l].array() / c1) / ((vW[l].array() / c2).sqrt() + p.epsilon);
        layers[l].bias.array() -=
            p.learning_rate * (mb[l].array() / c1) / ((vb[l].array() / c2).sqrt() + p.epsilon);
      }
    }
  }
  TrainResult r;
  r.train_rmse = rmse_of(train);
  r.validation_rmse = rmse_of(val);
  r.train_samples = n_train;
  r.validation_samples = n_val;
  r.epochs = p.epochs;
  return r;
}

std::string mlp_to_text(const Mlp& net) {
  std::string s = "tandem-mlp 1\n";
  s += fmt::format("layers {}\n", net.layers().size());
  for (const auto& L : net.layers()) {
    s += fmt::format("dense {} {}\n", L.weights.rows(), L.weights.cols());
    for (int i = 0; i < L.weights.rows(); ++i) {
      for (int j = 0; j < L.weights.cols(); ++j)
        s += fmt::format("{}{:.17g}", j ? " " : "", L.weights(i, j));
      s += "\n";
    }
    for (int i = 0; i < L.bias.size(); ++i) s += fmt::format("{}{:.17g}", i ? " " : "", L.bias(i));
    s += "\n";
  }
  s += "end\n";
  return s;
}

namespace {

/// Whitespace-separated tokens with their line numbers.
class Tokens {
 public:
  // Lines are 0-based, as ConfigError expects.
  Tokens(const std::string& text, std::string name) : name_(std::move(name)) {
    int line = 0;
    std::size_t i = 0;
    while (i < text.size()) {
      if (text[i] == '\n') ++line;
      if (std::isspace(static_cast<unsigned char>(text[i]))) {
        ++i;
        continue;
      }
      std::size_t j = i;
      while (j < text.size() && !std::isspace(static_cast<unsigned char>(text[j]))) ++j;
      tok_.push_back({text.substr(i, j - i), line});
      i = j;
    }
  }
  bool done() const { return pos_ >= tok_.size(); }
  /// Tokens not read yet.
  std::size_t remaining() const { return tok_.size() - pos_; }
  int line() const { return done() ? (tok_.empty() ? 0 : tok_.back().line) : tok_[pos_].line; }
  std::string word(const char* what) {
    if (done()) fail(what, "end of file", "more data");
    return tok_[pos_++].text;
  }
  void expect(const std::string& w) {
    const std::string got = word(w.c_str());
    if (got != w) fail(w.c_str(), got, "'" + w + "'");
  }
  double number(const char* what) {
    const int ln = line();
    const std::string w = word(what);
    double v = 0.0;
    const auto [ptr, ec] = std::from_chars(w.data(), w.data() + w.size(), v);
    if (ec != std::errc() || ptr != w.data() + w.size() || !std::isfinite(v))
      throw ConfigError(name_, what, w, "a finite number", ln);
    return v;
  }
  long integer(const char* what, long lo, long hi) {
    const int ln = line();
    const std::string w = word(what);
    long v = 0;
    const auto [ptr, ec] = std::from_chars(w.data(), w.data() + w.size(), v);
    if (ec != std::errc() || ptr != w.data() + w.size() || v < lo || v > hi)
      throw ConfigError(name_, what, w, fmt::format("an integer in [{}, {}]", lo, hi), ln);
    return v;
  }
  [[noreturn]] void fail(const char* key, const std::string& value, const std::string& allowed) {
    throw ConfigError(name_, key, value, allowed, line());
  }
  const std::string& name() const { return name_; }

 private:
  struct Tok {
    std::string text;
    int line;
  };
  std::vector<Tok> tok_;
  std::size_t pos_ = 0;
  std::string name_;
};

Mlp parse_mlp(Tokens& tk) {
  tk.expect("tandem-mlp");
  const long version = tk.integer("version", 1, 1000);
  if (version != 1) tk.fail("version", std::to_string(version), "1");
  tk.expect("layers");
  const long n = tk.integer("layers", 1, kMaxLayers);
  std::vector<DenseLayer> layers;
  for (long l = 0; l < n; ++l) {
    const int dense_line = tk.line();
    tk.expect("dense");
    const long rows = tk.integer("dense outputs", 1, kMaxLayerWidth);
    const long cols = tk.integer("dense inputs", 1, kMaxLayerWidth);
    if (!layers.empty() && cols != layers.back().weights.rows())
      tk.fail("dense inputs", std::to_string(cols),
              fmt::format("{} (outputs of the previous layer)", layers.back().weights.rows()));
    // A size is only believed if the text holds that many numbers: a corrupt or hostile size
    // must not allocate (a 4096 x 4096 layer is 128 MiB).
    const auto numbers = static_cast<std::size_t>(rows * cols + rows);
    if (numbers > tk.remaining())
      throw ConfigError(tk.name(), "dense", fmt::format("{} x {}", rows, cols),
                        fmt::format("a layer whose {} weights and biases follow in the file (it "
                                    "holds {} more words)",
                                    numbers, tk.remaining()),
                        dense_line);
    DenseLayer L{MatX(rows, cols), VecX(rows)};
    for (long i = 0; i < rows; ++i)
      for (long j = 0; j < cols; ++j) L.weights(i, j) = tk.number("weight");
    for (long i = 0; i < rows; ++i) L.bias(i) = tk.number("bias");
    layers.push_back(std::move(L));
  }
  tk.expect("end");
  return Mlp(std::move(layers));
}

}  // namespace

Mlp mlp_from_text(const std::string& text, const std::string& name) {
  Tokens tk(text, name);
  Mlp net = parse_mlp(tk);
  if (!tk.done()) tk.fail("end", tk.word("trailing"), "nothing after 'end'");
  return net;
}

}  // namespace tandem::prediction
