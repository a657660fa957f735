#include "tandem/core/malloc_guard.hpp"

#include <memory>
#include <vector>

#include <gtest/gtest.h>

#include "tandem/core/types.hpp"

namespace tandem {
namespace {

// Keeps allocations observable: the compiler may drop a new/delete pair whose result is unused.
void* volatile g_sink = nullptr;

TEST(MallocGuard, CountsNewVectorAndEigen) {
  ASSERT_TRUE(MallocGuard::counting());  // replaced malloc, or ASan's hook under make test-sanitize
  MallocGuard guard;
  auto p = std::make_unique<int>(3);
  g_sink = p.get();
  EXPECT_EQ(guard.count(), 1);
  std::vector<double> v(10);
  g_sink = v.data();
  EXPECT_EQ(guard.count(), 2);
  Eigen::MatrixXd m(4, 4);
  g_sink = m.data();
  EXPECT_EQ(guard.count(), 3);
}

TEST(MallocGuard, FixedSizeTypesDoNotAllocate) {
  JointVec q(6);
  Jacobian6 J(6, 6);
  MallocGuard guard;
  q.setConstant(1.0);
  J.setIdentity();
  JointVec r = J * q;
  Mat6 A = Mat6::Identity() * 2.0;
  Vec6 x = A.ldlt().solve(Vec6::Ones());
  EXPECT_EQ(guard.count(), 0);
  EXPECT_EQ(r.size(), 6);
  EXPECT_EQ(x[0], 0.5);
}

TEST(MallocGuard, NestedScopesCountIndependently) {
  MallocGuard outer;
  {
    auto a = std::make_unique<int>(1);
    g_sink = a.get();
  }
  {
    MallocGuard inner;
    auto b = std::make_unique<int>(2);
    g_sink = b.get();
    EXPECT_EQ(inner.count(), 1);
  }
  EXPECT_EQ(outer.count(), 2);
}

}  // namespace
}  // namespace tandem
