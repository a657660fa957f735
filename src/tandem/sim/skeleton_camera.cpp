#include "tandem/sim/skeleton_camera.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "tandem/core/numbers.hpp"
#include "tandem/core/so3.hpp"
#include "tandem/sim/human_source.hpp"

namespace tandem::sim {
namespace {

Vec3 random_unit(std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  for (;;) {
    const Vec3 v(n(rng), n(rng), n(rng));
    if (v.norm() > 1e-6) return v.normalized();
  }
}

std::string vec_text(const Vec3& v) { return fmt::format("[{}, {}, {}]", v.x(), v.y(), v.z()); }

}  // namespace

Pose look_at(const Vec3& eye, const Vec3& target) {
  const Vec3 d = target - eye;
  if (!eye.allFinite() || !target.allFinite() || d.norm() < 1e-6) {
    throw ConfigError(
        "camera", "target", vec_text(target),
        fmt::format("a finite point other than the camera position {}", vec_text(eye)));
  }
  const Vec3 z = d.normalized();
  const Vec3 x_raw = z.cross(Vec3::UnitZ());
  if (x_raw.norm() < 1e-6) {
    throw ConfigError("camera", "target", vec_text(target),
                      "a point not straight above or below the camera (the view needs an up)");
  }
  const Vec3 x = x_raw.normalized();
  const Vec3 y = z.cross(x);
  Mat3 R;
  R << x, y, z;
  return {eye, Quat(R).normalized()};
}

SkeletonCameraParams primary_camera_params() { return SkeletonCameraParams(); }

SkeletonCameraParams secondary_camera_params() {
  SkeletonCameraParams p;
  p.id = 1;
  p.position = Vec3(-0.6, -1.6, 0.6);
  p.target = Vec3(0.7, 0.1, 0.2);
  p.noise_scale = 1.5;
  p.orientation_noise = 0.045;
  p.latency = 0.065;  // another model of camera and driver: frames arrive out of stamp order
  p.seed = 2;
  return p;
}

SkeletonCamera::SkeletonCamera(const SkeletonCameraParams& p) : p_(p) {
  validate_params(p_, "SkeletonCameraParams");
  if (p_.min_depth >= p_.max_depth) {
    throw ConfigError("SkeletonCameraParams", "min_depth", fmt::format("{}", p_.min_depth),
                      fmt::format("below max_depth = {}", p_.max_depth));
  }
  if (p_.outlier_min > p_.outlier_max) {
    throw ConfigError("SkeletonCameraParams", "outlier_min", fmt::format("{}", p_.outlier_min),
                      fmt::format("at most outlier_max = {}", p_.outlier_max));
  }
  for (std::size_t i = 0; i < p_.occlusions.size(); ++i) {
    const OcclusionEpisode& o = p_.occlusions[i];
    if (!(std::isfinite(o.begin) && std::isfinite(o.end) && o.begin < o.end && o.freeze >= 0.0)) {
      throw ConfigError("SkeletonCameraParams", fmt::format("occlusions[{}]", i),
                        fmt::format("begin {} end {} freeze {}", o.begin, o.end, o.freeze),
                        "finite begin < end and freeze >= 0");
    }
  }
  // Frames in flight: those captured within the latency (jitter well beyond its std), so that
  // capturing in a control loop does not grow the queue.
  queue_.reserve(static_cast<std::size_t>(std::ceil((p_.latency + 10.0 * p_.latency_jitter) / p_.period)) + 16);
  X_RC_nominal_ = look_at(p_.position, p_.target);
  rng_.seed(static_cast<std::uint64_t>(p_.seed) * 0xD1B54A32D192ED03ull + 0x8CB92BA72F3D8DD7ull);
  // The calibration error, in the camera frame: X_RC_true = X_RC_nominal * delta.
  const Vec3 dt = p_.calibration_error_translation * random_unit(rng_);
  const Vec3 dr = p_.calibration_error_rotation * random_unit(rng_);
  X_RC_true_ = X_RC_nominal_ * Pose{dt, quat_exp(dr)};
  X_CR_true_ = X_RC_true_.inverse();
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  next_capture_ = p_.phase >= 0.0 ? std::fmod(p_.phase, p_.period) : p_.period * u01(rng_);
  for (auto& j : jitter_) {
    j.a1 = p_.bone_jitter;
    j.a2 = p_.bone_jitter;
    j.f1 = 0.2 + 0.8 * u01(rng_);
    j.f2 = 0.2 + 0.8 * u01(rng_);
    j.p1 = 2.0 * kPi * u01(rng_);
    j.p2 = 2.0 * kPi * u01(rng_);
  }
}

double SkeletonCamera::bone_stretch(std::size_t b, double t) const noexcept {
  const Jitter& j = jitter_[b];
  return j.a1 * std::sin(2.0 * kPi * j.f1 * t + j.p1) +
         j.a2 * std::sin(2.0 * kPi * j.f2 * t + j.p2);
}

const OcclusionEpisode* SkeletonCamera::occlusion_at(double t) const noexcept {
  for (const OcclusionEpisode& o : p_.occlusions) {
    if (t >= o.begin && t < o.end) return &o;
  }
  return nullptr;
}

void SkeletonCamera::capture(const model::SkeletonFrame& truth_R) {
  const double t = next_capture_;
  next_capture_ += p_.period;
  ++counters_.captured;
  std::normal_distribution<double> n01(0.0, 1.0);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  auto stamp_and_queue = [&](DeliveredFrame& f) {
    f.capture_time = t;
    f.frame.stamp = t + p_.stamp_noise * n01(rng_);
    f.delivery_time = t + p_.latency + std::abs(p_.latency_jitter * n01(rng_));
    queue_.push_back(f);
    ++counters_.published;
  };

  const OcclusionEpisode* occ = occlusion_at(t);
  if (occ != nullptr && occ->all_joints) {
    if (have_last_ && t < occ->begin + occ->freeze && last_seen_ >= occ->begin - 2.0 * p_.period) {
      DeliveredFrame f = last_;  // the tracker repeats what it saw last
      f.defects = FrameDefects();
      f.defects.frozen = true;
      ++counters_.frozen;
      stamp_and_queue(f);
    } else {
      ++counters_.no_body;
    }
    return;
  }

  // The tracker's bones change length: each bone's far joint slides along the true bone.
  std::array<Vec3, model::kSkeletonJoints> p_R = truth_R.position;
  for (std::size_t b = 0; b < model::kBones.size(); ++b) {
    const auto from = static_cast<std::size_t>(model::index(model::kBones[b].from));
    const auto to = static_cast<std::size_t>(model::index(model::kBones[b].to));
    p_R[to] += bone_stretch(b, t) * (truth_R.position[to] - truth_R.position[from]);
  }

  DeliveredFrame f;
  f.frame.camera = p_.id;
  const double s = p_.noise_scale;
  const double tan_h = std::tan(0.5 * p_.horizontal_fov), tan_v = std::tan(0.5 * p_.vertical_fov);
  int visible = 0;
  for (std::size_t j = 0; j < model::kSkeletonJoints; ++j) {
    Vec3 pc = X_CR_true_ * p_R[j];
    const double z = pc.z();
    const double sl = s * (p_.lateral_noise + p_.lateral_noise_per_metre * std::max(z, 0.0));
    const double sd = s * (p_.depth_noise + p_.depth_noise_per_metre2 * z * z);
    const double n0 = n01(rng_), n1 = n01(rng_), n2 = n01(rng_);
    const Vec3 nr(n01(rng_), n01(rng_), n01(rng_));
    const double u_loss = u01(rng_), u_nan = u01(rng_);
    const bool in_view = z >= p_.min_depth && z <= p_.max_depth && std::abs(pc.x()) <= tan_h * z &&
                         std::abs(pc.y()) <= tan_v * z;
    const bool hidden = occ != nullptr && occ->hidden[j];
    pc += Vec3(sl * n0, sl * n1, sd * n2);
    const Quat qc =
        (quat_exp(s * p_.orientation_noise * nr) * X_CR_true_.orientation * truth_R.orientation[j])
            .normalized();
    if (!in_view || hidden || u_loss < p_.joint_loss_probability) {
      f.frame.valid[j] = false;
      f.frame.position[j] = Vec3::Constant(kNaN);
      f.frame.orientation[j] = Quat(kNaN, kNaN, kNaN, kNaN);
      ++counters_.joints_lost;
      continue;
    }
    f.frame.valid[j] = true;
    f.frame.position[j] = pc;
    f.frame.orientation[j] = qc;
    ++visible;
    if (u_nan < p_.nan_probability) {
      f.frame.position[j] = Vec3(kNaN, pc.y(), pc.z());
      ++counters_.nan_joints;
    }
  }
  if (visible == 0) {
    ++counters_.no_body;
    return;
  }
  // Outliers (applied to visible joints only; camera frame).
  auto jump = [&]() -> Vec3 {
    const double mag = p_.outlier_min + (p_.outlier_max - p_.outlier_min) * u01(rng_);
    return mag * random_unit(rng_);
  };
  std::uniform_int_distribution<int> pick(0, model::kSkeletonJoints - 1);
  if (u01(rng_) < p_.outlier_probability) {
    const auto j = static_cast<std::size_t>(pick(rng_));
    const Vec3 d = jump();
    if (f.frame.valid[j]) {
      f.frame.position[j] += d;
      f.defects.outlier[j] = true;
      ++counters_.outliers;
    }
  }
  if (u01(rng_) < p_.skeleton_jump_probability) {
    const Vec3 d = jump();
    for (std::size_t j = 0; j < model::kSkeletonJoints; ++j) {
      if (!f.frame.valid[j]) continue;
      f.frame.position[j] += d;
      f.defects.outlier[j] = true;
    }
    f.defects.skeleton_jump = true;
    ++counters_.skeleton_jumps;
  }
  if (u01(rng_) < p_.flip_probability) {
    const auto j = static_cast<std::size_t>(pick(rng_));
    const Vec3 axis = random_unit(rng_);
    if (f.frame.valid[j]) {
      f.frame.orientation[j] = (quat_exp(kPi * axis) * f.frame.orientation[j]).normalized();
      f.defects.flipped[j] = true;
      ++counters_.flips;
    }
  }
  if (u01(rng_) < p_.dropout_probability) {
    ++counters_.dropped;
    return;
  }
  stamp_and_queue(f);
  last_ = f;
  have_last_ = true;
  last_seen_ = t;
}

void SkeletonCamera::capture_until(const HumanSource& human, double t) {
  while (next_capture_ <= t) capture(human.skeleton(next_capture_));
}

std::size_t SkeletonCamera::deliver(double now, std::vector<DeliveredFrame>& out) {
  // In place, so that a consumer in a control loop (out with room reserved) allocates nothing:
  // the frames due keep their queue order into out, the others theirs in the queue, then the
  // due ones are sorted by delivery time (insertion sort: stable, and there are only a few).
  const std::size_t first = out.size();
  std::size_t kept = 0;
  for (std::size_t i = 0; i < queue_.size(); ++i) {
    if (queue_[i].delivery_time > now) {
      if (kept != i) queue_[kept] = queue_[i];
      ++kept;
    } else {
      out.push_back(queue_[i]);
    }
  }
  queue_.erase(queue_.begin() + static_cast<std::ptrdiff_t>(kept), queue_.end());
  for (std::size_t i = first + 1; i < out.size(); ++i) {
    const DeliveredFrame f = out[i];
    std::size_t j = i;
    for (; j > first && out[j - 1].delivery_time > f.delivery_time; --j) out[j] = out[j - 1];
    out[j] = f;
  }
  return out.size() - first;
}

std::vector<DeliveredFrame> SkeletonCamera::record(const SkeletonCameraParams& p,
                                                   const HumanSource& human, double t_end) {
  SkeletonCamera cam(p);
  cam.capture_until(human, t_end);
  std::vector<DeliveredFrame> out;
  cam.deliver(std::numeric_limits<double>::infinity(), out);
  return out;
}

}  // namespace tandem::sim
