#include "tandem/model/capsule_cover.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "tandem/core/numbers.hpp"
#include "tandem/model/capsule_distance.hpp"
#include "tandem/model/data_paths.hpp"

namespace tandem::model {
namespace {

/// Largest (axis distance - radius) over points sampled inside and on the shape: <= 0 when the
/// capsule covers it.
double worst_excess(const ToolShape& s, const Capsule& c, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0), u01(0.0, 1.0);
  double worst = -kInf;
  for (int n = 0; n < 20000; ++n) {
    Vec3 p;
    const bool surface = n % 2 == 0;  // half on the boundary, where a cover is tight
    switch (s.type) {
      case ToolShape::Type::box: {
        Vec3 f(u(rng), u(rng), u(rng));
        if (surface) f[n % 3] = f[n % 3] < 0 ? -1.0 : 1.0;
        if (n % 10 == 0) f = Vec3(f.x() < 0 ? -1 : 1, f.y() < 0 ? -1 : 1, f.z() < 0 ? -1 : 1);
        p = s.center + f.cwiseProduct(s.half_size);
        break;
      }
      case ToolShape::Type::sphere: {
        Vec3 d(u(rng), u(rng), u(rng));
        p = s.center + s.radius * (surface ? 1.0 : u01(rng)) * d.normalized();
        break;
      }
      default: {  // cylinder (and capsule: its cylinder part)
        const Vec3 axis = s.to - s.from;
        const Vec3 e1 = any_perpendicular(axis), e2 = axis.normalized().cross(e1);
        const double phi = 3.14159265358979 * u(rng);
        const double r = s.radius * (surface ? 1.0 : std::sqrt(u01(rng)));
        p = s.from + u01(rng) * axis + r * (std::cos(phi) * e1 + std::sin(phi) * e2);
      }
    }
    worst = std::max(worst, closest_point_on_segment(p, c.a, c.b).distance - c.radius);
  }
  return worst;
}

// The covers of the shipped gripper (every shape type it uses) and of one shape of each type
// contain every sampled point (1e-12 m for rounding), and are not loose beyond the stated
// construction: a box's corner lies on its capsule's surface (excess 0 at the corners).
TEST(CapsuleCover, CoversEveryShapeOfTheGripperAndEachType) {
  std::mt19937_64 rng(85);
  const ToolDescription tool = load_tool(data_dir() / "models/tools/gripper.yaml");
  ASSERT_EQ(tool.shapes.size(), 4u);
  for (const auto& s : tool.shapes) {
    const Capsule c = covering_capsule(s);
    const double e = worst_excess(s, c, rng);
    EXPECT_LE(e, 1e-12);
    EXPECT_GT(e, -1e-3);  // tight: some boundary point (a corner, the rim) touches the surface
  }
  ToolShape box;
  box.type = ToolShape::Type::box;
  box.center = Vec3(0.1, -0.2, 0.3);
  box.half_size = Vec3(0.02, 0.07, 0.01);  // longest along y
  const Capsule cb = covering_capsule(box);
  EXPECT_NEAR((cb.b - cb.a).norm(), 0.14, 1e-15);
  EXPECT_NEAR(cb.radius, std::hypot(0.02, 0.01), 1e-15);
  EXPECT_LE(worst_excess(box, cb, rng), 1e-12);
  ToolShape sphere;
  sphere.type = ToolShape::Type::sphere;
  sphere.center = Vec3(0, 0, 0.2);
  sphere.radius = 0.03;
  EXPECT_LE(worst_excess(sphere, covering_capsule(sphere), rng), 1e-12);
  // Mapped into another frame, the same capsules move rigidly.
  const Pose X{Vec3(0.1, 0.2, 0.3), Quat(Eigen::AngleAxisd(0.7, Vec3::UnitX()))};
  const auto mapped = covering_capsules(tool, X);
  ASSERT_EQ(mapped.size(), tool.shapes.size());
  EXPECT_LT((mapped[1].a - X * covering_capsule(tool.shapes[1]).a).norm(), 1e-15);
}

}  // namespace
}  // namespace tandem::model
