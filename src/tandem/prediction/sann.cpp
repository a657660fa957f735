#include "tandem/prediction/sann.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <sstream>

#include <fmt/format.h>

namespace tandem::prediction {

std::string sann_to_text(const SannModel& m) {
  return fmt::format(
             "tandem-sann 1\npast_points {}\nfuture_points {}\nsample_period {:.17g}\n"
             "position_scale {:.17g}\n",
             m.past_points, m.future_points, m.sample_period, m.position_scale) +
         mlp_to_text(m.mlp);
}

SannModel sann_from_text(const std::string& text, const std::string& name) {
  // Header: 5 "key value" lines; the rest is the MLP. Line numbers stay those of the file;
  // `ln` counts the lines read, so the current line is ln - 1 in ConfigError's 0-based terms.
  std::istringstream in(text);
  std::string line;
  int ln = 0;
  auto next = [&](const char* key) {
    std::string k, v;
    while (std::getline(in, line)) {
      ++ln;
      std::istringstream ls(line);
      if (ls >> k) {
        ls >> v;
        std::string extra;
        if (k != key || (ls >> extra))
          throw ConfigError(name, key, line, fmt::format("a line '{} <value>'", key), ln - 1);
        return v;
      }
    }
    throw ConfigError(name, key, "end of file", fmt::format("a line '{} <value>'", key),
                      std::max(ln - 1, 0));
  };
  auto number = [&](const char* key, double lo, double hi) {
    const std::string v = next(key);
    double x = 0.0;
    const auto [p, ec] = std::from_chars(v.data(), v.data() + v.size(), x);
    if (ec != std::errc() || p != v.data() + v.size() || !std::isfinite(x) || x < lo || x > hi)
      throw ConfigError(name, key, v, fmt::format("a number in [{}, {}]", lo, hi), ln - 1);
    return x;
  };
  SannModel m;
  const std::string magic = next("tandem-sann");
  if (magic != "1")
    throw ConfigError(name, "tandem-sann", magic, "version 1 (a file written by tandem)", ln - 1);
  auto integral = [&](const char* key, double lo, double hi) {
    const double x = number(key, lo, hi);
    if (x != std::floor(x))
      throw ConfigError(name, key, fmt::format("{}", x), "an integer", ln - 1);
    return static_cast<int>(x);
  };
  m.past_points = integral("past_points", 1, 100);
  m.future_points = integral("future_points", 1, 100);
  m.sample_period = number("sample_period", 1e-4, 10.0);
  m.position_scale = number("position_scale", 1e-6, 100.0);
  std::string rest(static_cast<std::size_t>(ln), '\n');
  rest.append(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  m.mlp = mlp_from_text(rest, name);
  if (m.mlp.inputs() != 3 * m.past_points || m.mlp.outputs() != 3 * m.future_points)
    throw ConfigError(name, "dense", fmt::format("{} → {}", m.mlp.inputs(), m.mlp.outputs()),
                      fmt::format("a network {} → {} (3 past_points → 3 future_points)",
                                  3 * m.past_points, 3 * m.future_points));
  return m;
}

void sann_input(const Vec3* past, int n, double scale, VecX& out) noexcept {
  const Vec3& cur = past[n - 1];
  const double inv = 1.0 / scale;
  for (int i = 0; i < n; ++i) out.segment<3>(3 * i) = (past[i] - cur) * inv;
}

SannTrainingSet make_training_set(const std::vector<std::vector<Vec3>>& tracks, int past_points,
                                  int future_points, double position_scale) {
  long count = 0;
  const int span = past_points + future_points;
  for (const auto& tr : tracks)
    if (static_cast<int>(tr.size()) >= span) count += static_cast<long>(tr.size()) - span + 1;
  SannTrainingSet s{MatX(3 * past_points, count), MatX(3 * future_points, count)};
  VecX in(3 * past_points);
  long c = 0;
  for (const auto& tr : tracks) {
    for (int k = past_points - 1; k + future_points < static_cast<int>(tr.size()); ++k) {
      sann_input(&tr[static_cast<std::size_t>(k - past_points + 1)], past_points, position_scale,
                 in);
      s.inputs.col(c) = in;
      for (int j = 0; j < future_points; ++j)
        s.targets.col(c).segment<3>(3 * j) =
            (tr[static_cast<std::size_t>(k + 1 + j)] - tr[static_cast<std::size_t>(k)]) /
            position_scale;
      ++c;
    }
  }
  return s;
}

SannModel train_sann(const std::vector<std::vector<Vec3>>& tracks, const SannTrainParams& p,
                     TrainResult* result) {
  if (p.past_points < 1 || p.future_points < 1)
    throw ConfigError("SannTrainParams", "past_points/future_points",
                      fmt::format("{}/{}", p.past_points, p.future_points), "at least 1 each");
  SannModel m;
  m.past_points = p.past_points;
  m.future_points = p.future_points;
  m.sample_period = p.sample_period;
  m.position_scale = p.position_scale;
  std::vector<int> sizes{3 * p.past_points};
  sizes.insert(sizes.end(), p.hidden.begin(), p.hidden.end());
  sizes.push_back(3 * p.future_points);
  m.mlp = Mlp(sizes, p.train.seed);
  const SannTrainingSet set =
      make_training_set(tracks, p.past_points, p.future_points, p.position_scale);
  if (set.inputs.cols() < 2)
    throw ConfigError("training data", "windows", std::to_string(set.inputs.cols()),
                      fmt::format("at least 2 windows of {} consecutive points",
                                  p.past_points + p.future_points));
  const TrainResult r = train_mlp(m.mlp, set.inputs, set.targets, p.train);
  if (result) *result = r;
  return m;
}

SemiAdaptiveNet::SemiAdaptiveNet(const SannModel& model, const RlsPaaParams& p)
    : model_(model), p_(p) {
  validate_params(p_, "RlsPaaParams");
  if (model_.mlp.inputs() != 3 * model_.past_points ||
      model_.mlp.outputs() != 3 * model_.future_points || model_.mlp.layers().empty())
    throw ConfigError("SannModel", "mlp",
                      fmt::format("{} → {}", model_.mlp.inputs(), model_.mlp.outputs()),
                      fmt::format("{} → {}", 3 * model_.past_points, 3 * model_.future_points));
  const DenseLayer& last = model_.mlp.layers().back();
  const int nf = static_cast<int>(last.weights.cols()) + 1, no = model_.mlp.outputs();
  W0_.resize(nf, no);
  W0_.topRows(nf - 1) = last.weights.transpose();
  W0_.row(nf - 1) = last.bias.transpose();
  in_ = VecX::Zero(model_.mlp.inputs());
  Pphi_ = VecX::Zero(nf);
  err_ = VecX::Zero(no);
  target_ = VecX::Zero(no);
  out_ = VecX::Zero(no);
  reset();
}

void SemiAdaptiveNet::reset() noexcept {
  W_ = W0_;
  P_ = MatX::Identity(W0_.rows(), W0_.rows()) * p_.initial_gain;
  adaptations_ = 0;
}

void SemiAdaptiveNet::features(const Vec3* past, VecX& phi) const noexcept {
  sann_input(past, model_.past_points, model_.position_scale, in_);
  const VecX& h = model_.mlp.features(in_);
  phi.head(h.size()) = h;
  phi(h.size()) = 1.0;
}

void SemiAdaptiveNet::predict(const VecX& phi, const Vec3& current, Vec3* future) const noexcept {
  out_.noalias() = W_.transpose() * phi;
  for (int j = 0; j < model_.future_points; ++j)
    future[j] = current + model_.position_scale * out_.segment<3>(3 * j);
}

void SemiAdaptiveNet::adapt(const VecX& phi, const Vec3& base, const Vec3* actual) noexcept {
  if (!p_.enabled || !phi.allFinite() || !base.allFinite()) return;
  for (int j = 0; j < model_.future_points; ++j) {
    if (!actual[j].allFinite()) return;
    target_.segment<3>(3 * j) = (actual[j] - base) / model_.position_scale;
  }
  err_ = target_;
  err_.noalias() -= W_.transpose() * phi;  // χ̃(k+1|k), eq. 5.11
  Pphi_.noalias() = P_ * phi;
  const double denom = p_.lambda1 + p_.lambda2 * phi.dot(Pphi_);
  if (!(denom > 0.0) || !std::isfinite(denom)) return;
  W_.noalias() += (Pphi_ / denom) * err_.transpose();                  // eq. 5.12
  P_.noalias() -= (p_.lambda2 / denom) * (Pphi_ * Pphi_.transpose());  // eq. 5.13
  if (P_.trace() < p_.max_gain_trace) P_ /= p_.lambda1;
  ++adaptations_;
}

}  // namespace tandem::prediction
