#include "tandem/prediction/mlp.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "tandem/core/malloc_guard.hpp"

namespace tandem::prediction {
namespace {

TEST(Mlp, ForwardIsReluThenAffine) {
  // Hand-computed truth for a 2-3-1 network.
  DenseLayer h{MatX(3, 2), VecX(3)}, o{MatX(1, 3), VecX(1)};
  h.weights << 1, -1, 0.5, 2, -1, -1;
  h.bias << 0.1, -0.2, 0.0;
  o.weights << 1.0, -2.0, 3.0;
  o.bias << 0.5;
  Mlp net({h, o});
  VecX x(2), y(1);
  x << 0.3, 0.4;
  // hidden: [0.3-0.4+0.1, 0.15+0.8-0.2, -0.7] -> relu [0, 0.75, 0]
  {
    MallocGuard g;
    net.forward(x, y);
    EXPECT_EQ(g.count(), 0);
  }
  EXPECT_NEAR(y(0), 0.5 - 2.0 * 0.75, 1e-15);
  EXPECT_EQ(net.feature_size(), 3);
  EXPECT_NEAR(net.features(x)(1), 0.75, 1e-15);
  EXPECT_EQ(net.sizes(), (std::vector<int>{2, 3, 1}));
}

// Three draws of data, initial weights and shuffling (seed s: data s, weights s - 2, shuffle
// s - 4). The limits are from s = 5..12: train RMSE 0.011-0.022, validation 0.011-0.026,
// untrained 0.62-1.14.
TEST(Mlp, AdamLearnsALinearMapAndASmoothNonlinearOne) {
  for (const unsigned seed : {5u, 6u, 7u}) {
    // Independent truth: the generating functions, on held-out samples.
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(-1, 1);
    const int N = 600;
    MatX X(3, N), Y(2, N);
    for (int i = 0; i < N; ++i) {
      for (int r = 0; r < 3; ++r) X(r, i) = u(rng);
      Y(0, i) = 0.5 * X(0, i) - X(1, i) + 0.2;
      Y(1, i) = std::abs(X(2, i)) - 0.5 * X(0, i) * X(0, i);
    }
    Mlp net({3, 32, 2}, seed - 2);
    TrainParams p;
    p.epochs = 150;
    p.batch_size = 32;
    p.learning_rate = 3e-3;
    p.seed = seed - 4;
    const TrainResult r = train_mlp(net, X, Y, p);
    EXPECT_LT(r.train_rmse, 0.03) << "seed " << seed;
    EXPECT_LT(r.validation_rmse, 0.035) << "seed " << seed;
    EXPECT_EQ(r.train_samples + r.validation_samples, N);
    // Untrained baseline for comparison: the same architecture, no training.
    Mlp untrained({3, 32, 2}, seed - 2);
    TrainParams none = p;
    none.epochs = 1;
    none.learning_rate = 1e-12;
    EXPECT_GT(train_mlp(untrained, X, Y, none).train_rmse, 20 * r.train_rmse) << "seed " << seed;
  }
}

TEST(Mlp, TrainingIsDeterministicForASeed) {
  MatX X = MatX::Random(2, 50), Y = MatX::Random(1, 50);
  Mlp a({2, 4, 1}, 9), b({2, 4, 1}, 9);
  TrainParams p;
  p.epochs = 5;
  train_mlp(a, X, Y, p);
  train_mlp(b, X, Y, p);
  EXPECT_EQ(mlp_to_text(a), mlp_to_text(b));
}

TEST(Mlp, TextRoundTripIsExact) {
  Mlp net({9, 7, 5, 30}, 42);
  const Mlp back = mlp_from_text(mlp_to_text(net), "net.txt");
  ASSERT_EQ(back.sizes(), net.sizes());
  for (std::size_t l = 0; l < net.layers().size(); ++l) {
    EXPECT_EQ(back.layers()[l].weights, net.layers()[l].weights);
    EXPECT_EQ(back.layers()[l].bias, net.layers()[l].bias);
  }
}

TEST(Mlp, LoaderNamesWhatIsWrong) {
  const std::string good = mlp_to_text(Mlp({2, 2, 1}, 1));
  auto fails_with = [](const std::string& text, const std::string& needle) {
    try {
      mlp_from_text(text, "bad.txt");
      ADD_FAILURE() << "accepted: " << text;
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("bad.txt"), std::string::npos) << e.what();
    }
  };
  fails_with("hello 1\n", "tandem-mlp");
  fails_with("tandem-mlp 2\nlayers 1\n", "version");
  fails_with(good.substr(0, good.size() / 2), "");  // truncated
  fails_with(good + "extra\n", "end");              // trailing data
  std::string nan = good;
  nan.replace(nan.find("dense 2 2\n") + 10, 1, "nan ");
  fails_with(nan, "finite");
  fails_with("tandem-mlp 1\nlayers 2\ndense 1 2\n1 1\n0\ndense 1 3\n1 1 1\n0\nend\n", "inputs");
  EXPECT_THROW(Mlp(std::vector<int>{3}, 1), ConfigError);
  EXPECT_THROW(Mlp(std::vector<int>{3, 0, 1}, 1), ConfigError);
}

// A size is believed only up to kMaxLayerWidth and only if the file holds the numbers it
// announces; both are checked before the layer is allocated (a 100000 x 100000 layer is 80 GB:
// before the check it ended in std::bad_alloc, under ASan in an abort).
TEST(Mlp, LyingSizesAreRejectedBeforeAnythingIsAllocated) {
  auto message = [](const std::string& text) -> std::string {
    try {
      mlp_from_text(text, "lie.txt");
    } catch (const ConfigError& e) {
      return e.what();
    }
    return "(accepted)";
  };
  const std::string huge = message("tandem-mlp 1\nlayers 1\ndense 100000 100000\n1 2 3\nend\n");
  EXPECT_NE(huge.find("lie.txt:3:"), std::string::npos) << huge;
  EXPECT_NE(huge.find("[1, 4096]"), std::string::npos) << huge;
  // Within the cap, but the file is far shorter than 4096 * 4096 + 4096 numbers.
  const std::string short_file = message("tandem-mlp 1\nlayers 1\ndense 4096 4096\n1 2 3\nend\n");
  EXPECT_NE(short_file.find("lie.txt:3:"), std::string::npos) << short_file;
  EXPECT_NE(short_file.find("16781312 weights and biases"), std::string::npos) << short_file;
  EXPECT_NE(short_file.find("holds 4 more"), std::string::npos) << short_file;
  // The exact count passes that check (and the numbers are read).
  const Mlp ok = mlp_from_text("tandem-mlp 1\nlayers 1\ndense 1 2\n0.5 -1\n0.25\nend\n", "ok.txt");
  EXPECT_EQ(ok.sizes(), (std::vector<int>{2, 1}));
  EXPECT_THROW(Mlp(std::vector<int>{3, kMaxLayerWidth + 1, 1}, 1), ConfigError);
}

// Messages name the line the problem is on, counted from 1 like an editor does.
TEST(Mlp, LoaderNamesTheLineOfTheProblem) {
  try {
    mlp_from_text("tandem-mlp 1\nlayers 1\ndense 1 2\n0.5 nan\n0.25\nend\n", "l.txt");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("l.txt:4:"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace tandem::prediction
