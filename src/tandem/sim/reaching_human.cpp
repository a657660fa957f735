#include "tandem/sim/reaching_human.hpp"
#include "tandem/core/minimum_jerk_shape.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

namespace tandem::sim {

const char* to_string(ReachTarget t) noexcept {
  switch (t) {
    case ReachTarget::robot:
      return "robot";
    case ReachTarget::object:
      return "object";
    case ReachTarget::home:
      return "home";
  }
  return "?";
}

namespace {

Vec3 unit_random(std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  Vec3 v(n(rng), n(rng), n(rng));
  return v.normalized();
}

/// The true hand path of one movement (before tremor).
struct Segment {
  ReachingMovement m;
  double T1 = 1.0;               // primary duration
  double asym = 0.0;             // phase warp
  Vec3 arc{Vec3::Zero()};        // lateral arc vector (height of the arc)
  Vec3 aim_error{Vec3::Zero()};  // primary aims at to + aim_error, corrected back
  double t2 = 0.0, T2 = 0.0;     // correction start (from t_start) and duration

  Vec3 at(double t) const {
    const double tau = std::clamp((t - m.t_start) / T1, 0.0, 1.0);
    const double s = minimum_jerk_shape(tau + asym * tau * (1.0 - tau));
    const Vec3 primary_to = m.to + aim_error;
    Vec3 x = m.from + (primary_to - m.from) * s + arc * (4.0 * s * (1.0 - s));
    if (T2 > 0.0) x -= aim_error * minimum_jerk_shape((t - m.t_start - t2) / T2);
    return x;
  }
};

}  // namespace

ReachingPerson sample_person(const ReachingSceneParams& scene, int id, std::uint64_t seed) {
  std::mt19937_64 rng(seed * 7919u + static_cast<std::uint64_t>(id) * 104729u + 17u);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  auto in = [&](double a, double b) { return a + (b - a) * u(rng); };
  ReachingPerson p;
  p.id = id;
  p.duration_offset = scene.tempo * in(0.4, 0.7);
  p.duration_per_metre = scene.tempo * in(0.8, 1.4);
  p.asymmetry = in(-0.25, 0.25);
  p.curvature = scene.curvature_scale * in(0.0, 0.10);
  Vec3 dir = Vec3::UnitZ() + 0.6 * unit_random(rng);  // arcs are mostly upwards
  p.curvature_direction = dir.normalized();
  p.correction_probability = in(0.0, 0.4);
  p.grasp_offset = unit_random(rng) * in(0.0, 0.04);
  p.tremor_amplitude = in(0.0003, 0.0015);
  p.tremor_frequency = in(8.0, 12.0);
  p.tracker_noise = in(scene.noise_min, scene.noise_max);
  p.home = scene.home + Vec3(in(-0.05, 0.05), in(-0.05, 0.05), in(0.0, 0.03));
  for (const Vec3& o : scene.objects)
    p.objects.push_back(o + unit_random(rng) * in(0.0, scene.object_jitter));
  return p;
}

ReachingSession simulate_reaching(const ReachingPerson& person, const ReachingSceneParams& scene,
                                  const std::function<Vec3(double)>& end_effector, int movements,
                                  std::uint64_t seed) {
  std::mt19937_64 rng(seed * 6364136223846793005ull + static_cast<std::uint64_t>(person.id) + 1u);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  auto in = [&](double a, double b) { return a + (b - a) * u(rng); };
  ReachingSession s;
  s.person = person;

  // 1. The movement plan.
  std::vector<Segment> segs;
  std::vector<std::pair<double, double>> grasp;  // [t0, t1] the hand follows the tool
  Vec3 at = person.home;
  ReachTarget where = ReachTarget::home;
  int last_object = -1;
  double t = scene.initial_rest;
  const int n_obj = static_cast<int>(person.objects.size());
  for (int i = 0; i < movements; ++i) {
    ReachTarget next = ReachTarget::home;
    int obj = -1;
    if (where == ReachTarget::home) {
      next = (u(rng) < scene.robot_probability || n_obj == 0) ? ReachTarget::robot
                                                              : ReachTarget::object;
    } else if (where == ReachTarget::object && n_obj > 1 && u(rng) < scene.chain_probability) {
      next = ReachTarget::object;
    }
    if (next == ReachTarget::object) {
      do obj = static_cast<int>(u(rng) * n_obj) % n_obj;
      while (obj == last_object && n_obj > 1);
    }
    // After a grasp the hand has moved with the tool: it leaves from there.
    if (where == ReachTarget::robot) at = end_effector(t) + person.grasp_offset;
    Segment g;
    g.m.index = i;
    g.m.target = next;
    g.m.t_start = t;
    g.m.from = at;
    auto duration_for = [&](const Vec3& to) {
      const double d = (to - at).norm();
      return std::clamp((person.duration_offset + person.duration_per_metre * d) * in(0.9, 1.1),
                        scene.tempo * scene.duration_min, scene.tempo * scene.duration_max);
    };
    Vec3 to = next == ReachTarget::home     ? person.home
              : next == ReachTarget::object ? person.objects[static_cast<std::size_t>(obj)]
                                            : end_effector(t + 1.0) + person.grasp_offset;
    g.T1 = duration_for(to);
    g.asym = std::clamp(person.asymmetry + in(-0.05, 0.05), -0.3, 0.3);
    const bool corrected = u(rng) < person.correction_probability;
    if (corrected) {
      g.t2 = g.T1 * in(0.45, 0.65);
      g.T2 = g.T1 * in(0.45, 0.6);
    }
    const double total = std::max(g.T1, g.t2 + g.T2);
    if (next == ReachTarget::robot) {
      // Aim at where the tool will be on arrival (two fixed-point steps suffice: it is slow).
      for (int it = 0; it < 2; ++it) to = end_effector(t + total) + person.grasp_offset;
    }
    g.m.to = to;
    g.m.t_end = t + total;
    g.m.corrected = corrected;
    const Vec3 d = to - at;
    Vec3 side = person.curvature_direction -
                person.curvature_direction.dot(d.normalized()) * d.normalized();
    if (side.norm() < 1e-6) side = d.unitOrthogonal();
    g.arc = side.normalized() * (person.curvature * in(0.5, 1.5) * d.norm());
    if (corrected) {
      Vec3 e = unit_random(rng);
      e -= e.dot(d.normalized()) * d.normalized() * 0.5;
      g.aim_error = e.normalized() * in(0.03, 0.08);
    }
    segs.push_back(g);
    s.movements.push_back(g.m);
    const double dwell = in(scene.dwell_min, scene.dwell_max);
    if (next == ReachTarget::robot) grasp.emplace_back(g.m.t_end, g.m.t_end + dwell);
    t = g.m.t_end + dwell;
    at = to;
    where = next;
    if (obj >= 0) last_object = obj;
  }
  const double t_total = t + 0.5;

  // 2. True hand position at any time: movement, grasp (following the tool), or rest.
  const double ph1 = in(0, 2 * M_PI), ph2 = in(0, 2 * M_PI), ph3 = in(0, 2 * M_PI);
  auto truth = [&](double tt, int& movement) -> Vec3 {
    movement = -1;
    Vec3 x = person.home;
    // Last segment started before tt.
    const auto it = std::upper_bound(segs.begin(), segs.end(), tt,
                                     [](double v, const Segment& g) { return v < g.m.t_start; });
    if (it != segs.begin()) {
      const Segment& g = *(it - 1);
      if (tt <= g.m.t_end) {
        movement = g.m.index;
        x = g.at(tt);
      } else if (g.m.target == ReachTarget::robot) {
        x = end_effector(tt) + person.grasp_offset;  // grasping the tool, moving with it
      } else {
        x = g.m.to;
      }
    }
    const double w = 2 * M_PI * person.tremor_frequency * tt;
    x += person.tremor_amplitude *
         Vec3(std::sin(w + ph1), std::sin(1.07 * w + ph2), 0.7 * std::sin(0.93 * w + ph3));
    return x;
  };

  // 3. The tracker.
  // Standard normals scaled by sigma: std::normal_distribution requires sigma > 0, and a
  // noise-free tracker (sigma = 0) is a valid scene. z * sigma is what libstdc++ computes for
  // sigma > 0, so seeded runs keep their numbers.
  // One distribution each, as before: libstdc++ caches the second value of each polar draw.
  auto noise = [&, standard = std::normal_distribution<double>(0.0, 1.0)](
                   std::mt19937_64& g) mutable { return person.tracker_noise * standard(g); };
  auto jitter = [&, standard = std::normal_distribution<double>(0.0, 1.0)](
                    std::mt19937_64& g) mutable { return scene.stamp_jitter * standard(g); };
  const double p_end = 1.0 / std::max(1.0, scene.dropout_mean_length);
  bool dropping = false;
  const long n = static_cast<long>(std::floor(t_total / scene.sample_period));
  for (long k = 0; k < n; ++k) {
    ReachingFrame f;
    f.stamp = k * scene.sample_period +
              std::clamp(jitter(rng), -0.3 * scene.sample_period, 0.3 * scene.sample_period);
    f.truth = truth(f.stamp, f.movement);
    f.measured = f.truth + Vec3(noise(rng), noise(rng), noise(rng));
    if (dropping)
      dropping = u(rng) >= p_end;
    else
      dropping = u(rng) < scene.dropout_probability;
    f.valid = !dropping;
    if (f.valid && u(rng) < scene.nan_probability)
      f.measured.x() = std::numeric_limits<double>::quiet_NaN();
    s.frames.push_back(f);
    if (k > 3 && u(rng) < scene.out_of_order_probability)
      s.frames.push_back(s.frames[s.frames.size() - 3]);  // an old frame again
  }
  return s;
}

}  // namespace tandem::sim
