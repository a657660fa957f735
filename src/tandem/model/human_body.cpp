#include "tandem/model/human_body.hpp"

#include <algorithm>
#include <cmath>

#include "tandem/core/config.hpp"
#include "tandem/core/numbers.hpp"
#include "tandem/model/data_paths.hpp"
#include "tandem/model/description_yaml.hpp"

namespace tandem::model {

namespace {

/// YAML key of each body part's radius (sides share one value).
constexpr std::array<const char*, kBodyParts> kRadiusKey = {
    "head",    "torso", "upper_arm", "forearm", "hand",  "upper_arm",
    "forearm", "hand",  "thigh",     "shin",    "thigh", "shin"};

/// YAML key of each bone of kBones (sides share one value).
constexpr std::array<const char*, kBones.size()> kBoneKey = {
    "spine",   "neck", "shoulder", "upper_arm", "forearm", "hand", "shoulder", "upper_arm",
    "forearm", "hand", "hip",      "thigh",     "shin",    "hip",  "thigh",    "shin"};

// Largest plausible values, to catch unit slips (mm for m) at load time.
constexpr double kMaxRadius = 0.5;
constexpr double kMaxBone = 1.0;

HumanModel read_human(const ConfigNode& root) {
  HumanModel h;
  h.source_file = root.file();
  h.name = root.text("name");
  h.description = root.text("description", "");
  h.sources = read_strings(root, "sources");
  h.height = root.number("height", Range::open_closed(0.5, 2.5));
  const ConfigNode radii = root.at("radii");
  for (std::size_t i = 0; i < kRadiusKey.size(); ++i)
    h.radius[i] = radii.number(kRadiusKey[i], Range::open_closed(0.0, kMaxRadius));
  const ConfigNode bones = root.at("bones");
  for (std::size_t i = 0; i < kBoneKey.size(); ++i)
    h.bone_length[i] = bones.number(kBoneKey[i], Range::open_closed(0.0, kMaxBone));
  root.check_no_unknown_keys();
  return h;
}

bool finite_joint(const SkeletonFrame& s, const SkeletonMotion* m, int j) noexcept {
  const auto u = static_cast<std::size_t>(j);
  if (!s.valid[u] || !s.position[u].allFinite()) return false;
  return m == nullptr || (m->velocity[u].allFinite() && m->acceleration[u].allFinite());
}

}  // namespace

HumanModel parse_human_yaml(const std::string& text, const std::string& name) {
  return read_human(ConfigNode::parse_string(text, name));
}

HumanModel load_human(const std::filesystem::path& path) {
  return read_human(ConfigNode::parse_file(path));
}

std::filesystem::path find_human_file(const std::string& name_or_path) {
  namespace fs = std::filesystem;
  // The error_code forms: a name from a file may be anything, e.g. longer than a path may be.
  std::error_code no;
  if (name_or_path.find('/') != std::string::npos || fs::exists(name_or_path, no)) {
    if (!fs::exists(name_or_path, no))
      throw ConfigError(name_or_path, "human", name_or_path, "an existing file");
    return name_or_path;
  }
  const fs::path dir = data_dir() / "models/humans";
  const fs::path p = dir / (name_or_path + ".yaml");
  if (fs::exists(p, no)) return p;
  std::vector<std::string> stems;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (e.path().extension() == ".yaml") stems.push_back(e.path().stem().string());
  std::sort(stems.begin(), stems.end());
  std::string known;
  for (const auto& s : stems) known += (known.empty() ? "" : ", ") + s;
  throw ConfigError(dir.string(), "human", name_or_path, "one of: " + known + " (or a file path)");
}

int HumanBody::usable_count() const noexcept {
  int n = 0;
  for (const auto& p : parts) n += p.usable ? 1 : 0;
  return n;
}

Status build_human_body(const HumanModel& model, const SkeletonFrame& skeleton,
                        const SkeletonMotion* motion, HumanBody& out) noexcept {
  out.stamp = skeleton.stamp;
  int usable = 0;
  for (std::size_t i = 0; i < out.parts.size(); ++i) {
    BodyCapsule& c = out.parts[i];
    const int ja = index(kBodyPartJoints[i].from);
    const int jb = index(kBodyPartJoints[i].to);
    c = BodyCapsule{};
    c.capsule.radius = model.radius[i];
    if (motion != nullptr) {
      // NaN ages count as never measured (+inf), so a guard treats them as stale.
      const double age_a = motion->age[static_cast<std::size_t>(ja)];
      const double age_b = motion->age[static_cast<std::size_t>(jb)];
      c.age = std::isnan(age_a) || std::isnan(age_b) ? kInf : std::max(age_a, age_b);
    }
    if (!finite_joint(skeleton, motion, ja) || !finite_joint(skeleton, motion, jb) ||
        !(model.radius[i] >= 0.0)) {
      continue;  // unusable, zeros
    }
    const auto ua = static_cast<std::size_t>(ja), ub = static_cast<std::size_t>(jb);
    c.capsule.a = skeleton.position[ua];
    c.capsule.b = skeleton.position[ub];
    if (motion != nullptr) {
      c.velocity_a = motion->velocity[ua];
      c.velocity_b = motion->velocity[ub];
      c.acceleration_a = motion->acceleration[ua];
      c.acceleration_b = motion->acceleration[ub];
    }
    c.usable = true;
    ++usable;
  }
  if (usable == 0) return Status::invalid_input;
  return usable == kBodyParts ? Status::ok : Status::limited;
}

SkeletonFrame standing_skeleton(const HumanModel& model, const Pose& X_FP, double stamp) {
  auto len = [&](SkeletonJoint a, SkeletonJoint b) { return reference_bone_length(model, a, b); };
  using J = SkeletonJoint;
  std::array<Vec3, kSkeletonJoints> p{};
  p.fill(Vec3::Zero());
  auto at = [&](J j) -> Vec3& { return p[static_cast<std::size_t>(index(j))]; };
  const double ankle_height = 0.039 * model.height;  // Drillis & Contini (Winter fig. 4.1)
  const double hip_y = len(J::pelvis, J::hip_left);
  at(J::ankle_left) = Vec3(0, hip_y, ankle_height);
  at(J::ankle_right) = Vec3(0, -hip_y, ankle_height);
  at(J::knee_left) = at(J::ankle_left) + Vec3(0, 0, len(J::knee_left, J::ankle_left));
  at(J::knee_right) = at(J::ankle_right) + Vec3(0, 0, len(J::knee_right, J::ankle_right));
  at(J::hip_left) = at(J::knee_left) + Vec3(0, 0, len(J::hip_left, J::knee_left));
  at(J::hip_right) = at(J::knee_right) + Vec3(0, 0, len(J::hip_right, J::knee_right));
  at(J::pelvis) = 0.5 * (at(J::hip_left) + at(J::hip_right));  // hips level with the pelvis
  at(J::neck) = at(J::pelvis) + Vec3(0, 0, len(J::pelvis, J::neck));
  at(J::head) = at(J::neck) + Vec3(0, 0, len(J::neck, J::head));
  // Shoulders a little below the neck joint (30 degrees), arms hanging straight down.
  const double sh = len(J::neck, J::shoulder_left);
  for (const double side : {1.0, -1.0}) {
    const bool left = side > 0;
    const J s = left ? J::shoulder_left : J::shoulder_right;
    const J e = left ? J::elbow_left : J::elbow_right;
    const J w = left ? J::wrist_left : J::wrist_right;
    const J h = left ? J::hand_left : J::hand_right;
    at(s) = at(J::neck) + Vec3(0, side * sh * std::cos(M_PI / 6), -sh * std::sin(M_PI / 6));
    at(e) = at(s) - Vec3(0, 0, len(s, e));
    at(w) = at(e) - Vec3(0, 0, len(e, w));
    at(h) = at(w) - Vec3(0, 0, len(w, h));
  }
  SkeletonFrame f;
  f.stamp = stamp;
  f.camera = -1;
  for (std::size_t i = 0; i < p.size(); ++i) {
    f.position[i] = X_FP * p[i];
    f.orientation[i] = X_FP.orientation;
    f.valid[i] = true;
  }
  return f;
}

double reference_bone_length(const HumanModel& model, SkeletonJoint from,
                             SkeletonJoint to) noexcept {
  for (std::size_t i = 0; i < kBones.size(); ++i) {
    if ((kBones[i].from == from && kBones[i].to == to) ||
        (kBones[i].from == to && kBones[i].to == from))
      return model.bone_length[i];
  }
  return -1.0;
}

}  // namespace tandem::model
