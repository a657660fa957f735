#include "tandem/model/capsule_cover.hpp"

#include <cmath>

namespace tandem::model {

Capsule covering_capsule(const ToolShape& s) noexcept {
  Capsule c;
  switch (s.type) {
    case ToolShape::Type::capsule:
    case ToolShape::Type::cylinder:
      c.a = s.from;
      c.b = s.to;
      c.radius = s.radius;
      break;
    case ToolShape::Type::sphere:
      c.a = c.b = s.center;
      c.radius = s.radius;
      break;
    case ToolShape::Type::box: {
      // Longest half extent k along its axis; the other two give the cross-section.
      int k = 0;
      for (int i = 1; i < 3; ++i)
        if (s.half_size[i] > s.half_size[k]) k = i;
      const int i1 = (k + 1) % 3, i2 = (k + 2) % 3;
      Vec3 e = Vec3::Zero();
      e[k] = s.half_size[k];
      c.a = s.center - e;
      c.b = s.center + e;
      c.radius = std::hypot(s.half_size[i1], s.half_size[i2]);
      break;
    }
  }
  return c;
}

std::vector<Capsule> covering_capsules(const ToolDescription& tool, const Pose& X_FT) {
  std::vector<Capsule> out;
  out.reserve(tool.shapes.size());
  for (const auto& s : tool.shapes) {
    Capsule c = covering_capsule(s);
    c.a = X_FT * c.a;
    c.b = X_FT * c.b;
    out.push_back(c);
  }
  return out;
}

}  // namespace tandem::model
