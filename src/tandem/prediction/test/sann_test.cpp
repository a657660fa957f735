#include "tandem/prediction/sann.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "tandem/core/malloc_guard.hpp"
#include "tandem/prediction/minimum_jerk.hpp"

namespace tandem::prediction {
namespace {

TEST(Sann, InputsAreRelativeToTheCurrentPointAndScaled) {
  const Vec3 past[3] = {Vec3(1, 1, 1), Vec3(1.1, 1, 1), Vec3(1.3, 0.9, 1)};
  VecX in(9);
  sann_input(past, 3, 0.1, in);
  VecX want(9);
  want << -3, 1, 0, -2, 1, 0, 0, 0, 0;
  EXPECT_NEAR((in - want).norm(), 0.0, 1e-12);
}

TEST(Sann, TrainingWindowsCoverEveryPositionOfEachTrack) {
  std::vector<std::vector<Vec3>> tracks(2);
  for (int i = 0; i < 20; ++i) tracks[0].push_back(Vec3(0.01 * i, 0, 0));
  for (int i = 0; i < 5; ++i) tracks[1].push_back(Vec3::Zero());  // too short for 3 + 10
  const SannTrainingSet s = make_training_set(tracks, 3, 10, 0.1);
  ASSERT_EQ(s.inputs.cols(), 20 - 13 + 1);
  EXPECT_NEAR(s.inputs(0, 0), -0.2, 1e-12);                  // x_{k-2} − x_k = −0.02 m / 0.1
  EXPECT_NEAR(s.targets(3 * 9, 0), 0.01 * 10 / 0.1, 1e-12);  // x_{k+10} − x_k
}

TEST(Sann, TextRoundTripAndValidation) {
  SannModel m;
  m.mlp = Mlp({9, 6, 30}, 1);
  const SannModel b = sann_from_text(sann_to_text(m), "m.sann");
  EXPECT_EQ(b.past_points, 3);
  EXPECT_EQ(b.future_points, 10);
  EXPECT_DOUBLE_EQ(b.sample_period, 1.0 / 30.0);
  EXPECT_EQ(b.mlp.layers()[0].weights, m.mlp.layers()[0].weights);
  std::string wrong = sann_to_text(m);
  wrong.replace(wrong.find("future_points 10"), 16, "future_points 5");
  EXPECT_THROW(sann_from_text(wrong, "m.sann"), ConfigError);  // 30 outputs ≠ 3·5
  EXPECT_THROW(sann_from_text("tandem-mlp 1\n", "m.sann"), ConfigError);
  EXPECT_THROW(sann_from_text(sann_to_text(m).substr(0, 200), "m.sann"), ConfigError);
  try {
    std::string t = sann_to_text(m);
    t.replace(t.find("sample_period"), 13, "sample_perXod");
    sann_from_text(t, "m.sann");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("sample_period"), std::string::npos);
  }
}

TEST(Sann, HeaderAndNetworkErrorsNameTheirLine) {
  SannModel m;
  m.mlp = Mlp({9, 4, 30}, 1);
  std::string t = sann_to_text(m);
  t.replace(t.find("past_points 3"), 13, "past_points 300");
  try {
    sann_from_text(t, "m.sann");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("m.sann:2:"), std::string::npos) << e.what();
  }
  // The network starts on line 6 ("tandem-mlp 1"); its "dense" line is line 8.
  t = sann_to_text(m);
  t.replace(t.find("dense 4 9"), 9, "dense 100000 9");
  try {
    sann_from_text(t, "m.sann");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("m.sann:8:"), std::string::npos) << e.what();
  }
}

TEST(Sann, RlsPaaWithoutForgettingIsTheRegularisedLeastSquaresSolution) {
  // Independent truth: with λ1 = λ2 = 1 RLS minimises Σ‖χ − Wᵀφ‖² + ‖W − W0‖²/f0 exactly.
  SannModel m;
  m.past_points = 1;
  m.future_points = 1;
  m.position_scale = 1.0;
  m.mlp = Mlp({3, 5, 3}, 4);
  RlsPaaParams p;
  p.lambda1 = 1.0;
  p.lambda2 = 1.0;
  p.initial_gain = 10.0;
  SemiAdaptiveNet net(m, p);
  const int nf = net.feature_size();
  std::mt19937 rng(1);
  std::normal_distribution<double> n(0, 1);
  const MatX W0 = net.output_layer();
  MatX Wtrue = MatX::Zero(nf, 3);
  for (int i = 0; i < nf; ++i)
    for (int j = 0; j < 3; ++j) Wtrue(i, j) = n(rng);
  MatX A = MatX::Identity(nf, nf) / p.initial_gain, B = W0 / p.initial_gain;
  for (int s = 0; s < 40; ++s) {
    VecX phi(nf);
    for (int i = 0; i < nf; ++i) phi(i) = n(rng);
    const VecX y = Wtrue.transpose() * phi + 0.01 * VecX::NullaryExpr(3, [&] { return n(rng); });
    const Vec3 base(0.2, 0.3, 0.4);
    const Vec3 actual = base + Vec3(y(0), y(1), y(2));
    net.adapt(phi, base, &actual);
    A += phi * phi.transpose();
    B += phi * y.transpose();
  }
  const MatX Wls = A.ldlt().solve(B);
  EXPECT_NEAR((net.output_layer() - Wls).norm(), 0.0, 1e-8 * Wls.norm());
  EXPECT_EQ(net.adaptations(), 40);
  net.reset();
  EXPECT_EQ(net.output_layer(), W0);
}

TEST(Sann, RlsPaaWithForgettingIsTheExponentiallyWeightedLeastSquaresSolution) {
  // Independent truth for λ1 < 1 (λ2 = 1): F_k⁻¹ = λ1^k F_0⁻¹ + Σ_i λ1^(k−i) φ_i φ_iᵀ, and W_k
  // minimises Σ_i λ1^(k−i) ‖χ_i − Wᵀφ_i‖² + λ1^k ‖W − W0‖²/f0. Catches a misplaced 1/λ1.
  SannModel m;
  m.past_points = 1;
  m.future_points = 1;
  m.position_scale = 1.0;
  m.mlp = Mlp({3, 5, 3}, 7);
  RlsPaaParams p;
  p.lambda1 = 0.95;
  p.lambda2 = 1.0;
  p.initial_gain = 10.0;
  p.max_gain_trace = 1e12;  // forgetting never suspended here
  SemiAdaptiveNet net(m, p);
  const int nf = net.feature_size();
  std::mt19937 rng(11);
  std::normal_distribution<double> n(0, 1);
  const MatX W0 = net.output_layer();
  MatX A = MatX::Identity(nf, nf) / p.initial_gain, B = W0 / p.initial_gain;
  for (int s = 0; s < 60; ++s) {
    VecX phi(nf);
    for (int i = 0; i < nf; ++i) phi(i) = n(rng);
    // The true layer drifts, so forgetting matters for the answer.
    const VecX y = VecX::NullaryExpr(3, [&] { return n(rng); }) + 0.05 * s * phi.head(3);
    const Vec3 base(-0.1, 0.0, 0.2);
    const Vec3 actual = base + Vec3(y(0), y(1), y(2));
    net.adapt(phi, base, &actual);
    A = p.lambda1 * A + phi * phi.transpose();
    B = p.lambda1 * B + phi * y.transpose();
  }
  const MatX Wls = A.ldlt().solve(B);
  EXPECT_NEAR((net.output_layer() - Wls).norm(), 0.0, 1e-8 * Wls.norm());
}

/// Min-jerk-like reach with a skewed speed profile: `skew` moves the speed peak (a person's
/// style), a lateral arc of `arc` m.
std::vector<Vec3> reach(const Vec3& a, const Vec3& b, double T, double skew, double arc) {
  std::vector<Vec3> tr;
  const Vec3 d = b - a;
  const Vec3 side = d.cross(Vec3::UnitZ()).normalized();
  for (double t = -0.2; t < T + 0.3; t += 1.0 / 30.0) {
    const double tau = std::clamp(t / T, 0.0, 1.0);
    const double w = tau + skew * tau * (1 - tau);
    const double s = minimum_jerk_shape(w);
    tr.push_back(a + d * s + side * (arc * 4 * s * (1 - s)));
  }
  return tr;
}

/// Reaches between random points of a 0.8 m × 0.8 m table area; a person's duration grows
/// with the distance as T = t0 + k·distance (a Fitts-like law) with their own t0 and k.
std::vector<std::vector<Vec3>> people(std::uint32_t seed, double t0, double k, double skew,
                                      double arc, int n) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-0.4, 0.4), jitter(0.95, 1.05);
  std::vector<std::vector<Vec3>> out;
  for (int i = 0; i < n; ++i) {
    const Vec3 a(u(rng), u(rng), 0.1 * u(rng)), b(u(rng), u(rng), 0.1 * u(rng));
    out.push_back(reach(a, b, (t0 + k * (b - a).norm()) * jitter(rng), skew, arc));
  }
  return out;
}

double prediction_rmse(SemiAdaptiveNet& net, const std::vector<std::vector<Vec3>>& tracks,
                       bool adapt) {
  const int N = net.past_points(), M = net.future_points();
  VecX phi(net.feature_size());
  std::vector<Vec3> fut(static_cast<std::size_t>(M));
  double se = 0;
  long count = 0;
  for (const auto& tr : tracks) {
    std::vector<VecX> phis(tr.size(), VecX::Zero(net.feature_size()));
    for (int k = N - 1; k < static_cast<int>(tr.size()); ++k) {
      net.features(&tr[static_cast<std::size_t>(k - N + 1)], phis[static_cast<std::size_t>(k)]);
      const int j = k - M;  // table 5.1: the prediction made at j is complete now
      if (adapt && j >= N - 1)
        net.adapt(phis[static_cast<std::size_t>(j)], tr[static_cast<std::size_t>(j)],
                  &tr[static_cast<std::size_t>(j + 1)]);
      if (k + M < static_cast<int>(tr.size())) {
        net.predict(phis[static_cast<std::size_t>(k)], tr[static_cast<std::size_t>(k)], fut.data());
        for (int i = 0; i < M; ++i) {
          se += (fut[static_cast<std::size_t>(i)] - tr[static_cast<std::size_t>(k + 1 + i)])
                    .squaredNorm();
          ++count;
        }
      }
    }
  }
  return std::sqrt(se / count);
}

TEST(Sann, AdaptationReducesTheErrorOnAnotherPerson) {
  // Offline: people with a symmetric, straight reach and T = 0.5 s + 0.9 s/m · distance.
  // Online: a faster person (0.35 s + 0.5 s/m) with an early speed peak and a curved path.
  // RLS-PAA must make the predictions better than the offline network. (The gain is modest:
  // most of the error is the unknown remaining distance, which no output layer can know.)
  SannTrainParams tp;
  tp.hidden = {64};
  tp.train.epochs = 200;
  tp.train.learning_rate = 3e-3;
  const SannModel m = train_sann(people(1, 0.5, 0.9, 0.0, 0.0, 40), tp);
  const auto other = people(2, 0.35, 0.5, 0.3, 0.05, 15);
  RlsPaaParams rp;
  rp.lambda1 = 0.99;
  rp.initial_gain = 0.01;
  SemiAdaptiveNet fixed(m, rp), adaptive(m, rp);
  const double before = prediction_rmse(fixed, other, false);
  const double after = prediction_rmse(adaptive, other, true);
  RecordProperty("rmse_offline_m", std::to_string(before));
  RecordProperty("rmse_adapted_m", std::to_string(after));
  std::printf("S-ANN prediction RMSE on another person: offline %.4f m, adapted %.4f m\n", before,
              after);
  EXPECT_LT(after, 0.97 * before) << "offline " << before << " m, adapted " << after << " m";
  EXPECT_GT(adaptive.adaptations(), 100);
  EXPECT_EQ(fixed.adaptations(), 0);
  // Eleven more such people (seeds 3-13, the same offline network): the 3 % above is not every
  // person's (measured adapted / offline 0.904-0.982, seed 13 the worst), but the adaptation
  // makes none worse and the mean 0.940 (seed 2 included).
  double sum = after / before;
  for (std::uint32_t seed = 3; seed <= 13; ++seed) {
    const auto person = people(seed, 0.35, 0.5, 0.3, 0.05, 15);
    SemiAdaptiveNet f(m, rp), a(m, rp);
    const double off = prediction_rmse(f, person, false), on = prediction_rmse(a, person, true);
    EXPECT_LT(on, off) << "seed " << seed;
    sum += on / off;
  }
  EXPECT_LT(sum / 12, 0.96);
}

TEST(Sann, OnlineStepsAllocateNothing) {
  SannModel m;
  m.mlp = Mlp({9, 16, 16, 30}, 2);
  SemiAdaptiveNet net(m, RlsPaaParams{});
  std::vector<Vec3> tr = reach(Vec3(0, 0, 0), Vec3(0.4, 0.2, 0), 1.0, 0.1, 0.05);
  VecX phi(net.feature_size()), phi2(net.feature_size());
  Vec3 fut[10];
  MallocGuard g;
  net.features(&tr[0], phi);
  net.predict(phi, tr[2], fut);
  net.features(&tr[10], phi2);
  net.adapt(phi, tr[2], &tr[3]);
  EXPECT_EQ(g.count(), 0);
}

}  // namespace
}  // namespace tandem::prediction
