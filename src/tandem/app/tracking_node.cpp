#include "tandem/app/tracking_node.hpp"

#include <chrono>
#include <cmath>
#include <memory>
#include <ostream>
#include <thread>

#include <fmt/format.h>

#include "tandem/app/safety_person_stage.hpp"
#include "tandem/app/safety_stage.hpp"
#include "tandem/app/safety_tracking_stage.hpp"
#include "tandem/core/config.hpp"
#include "tandem/core/numbers.hpp"
#include "tandem/runtime/dds_endpoint.hpp"
#include "tandem/runtime/dds_mailbox.hpp"

namespace tandem::app {

namespace {

using Clock = std::chrono::steady_clock;

/// One person's tracking: the scripted person and the tracking stage, as the runner wires them.
struct TrackingRun {
  TrackingRun(const SafetyScenario& s, const SafetyHumanModels& m, int seed, bool true_radii)
      : person(params(s, seed), m.human),
        tracking(s, seed, m.seen, m.seen_one_camera, m.human, true_radii, person, out) {}
  static sim::HumanMotionParams params(const SafetyScenario& s, int seed) {
    sim::HumanMotionParams p = s.person;
    p.seed = seed;
    return p;
  }
  /// The person at cell time t (s), into r.
  void step(double t, std::int64_t index, double period, TrackedPerson& r) {
    runtime::Cycle c;
    c.time = t;
    c.index = index;
    c.period = period;
    person.update(c);
    tracking.update(c);
    out.read(r);
  }
  runtime::Latest<TrackedPerson> out;
  SafetyPersonStage person;
  SafetyTrackingStage tracking;
};

runtime::SkeletonSample skeleton_sample(double t, const estimation::FusedSkeleton& f) {
  runtime::SkeletonSample k;
  k.stamp = t;
  double newest = kInf;
  for (std::size_t j = 0; j < f.joints.size(); ++j) {
    const estimation::FusedJoint& fj = f.joints[j];
    k.valid[j] = fj.valid;
    k.position[j] = fj.position;
    k.orientation[j] = fj.orientation_valid ? fj.orientation.normalized() : Quat::Identity();
    if (fj.valid) newest = std::min(newest, fj.age);
  }
  k.known = f.state != estimation::TrackingState::unknown;
  k.age = std::isfinite(newest) ? newest : 0.0;
  return k;
}

class TrackingPublisher {
 public:
  TrackingPublisher(const runtime::DdsParticipant& p, const NodeOptions& o)
      : capsules_(p, tandem_msgs_msg_dds__BodyCapsules__desc, kNodeCapsulesTopic, node_qos(o)),
        true_radii_(p, tandem_msgs_msg_dds__BodyCapsules__desc, kNodeTrueRadiiTopic, node_qos(o)),
        skeleton_(p, tandem_msgs_msg_dds__SkeletonFused__desc, kNodeSkeletonTopic, node_qos(o)) {}
  /// Capsules (and the true-radii ones when asked), then the skeleton: the order the control
  /// node takes them in.
  void publish(double t, const TrackedPerson& r, bool true_radii) {
    runtime::BodyCapsulesSample c;
    c.stamp = t;
    c.body = r.body;
    c.known = r.known;
    c.guarded_parts = r.guarded_parts;
    c.max_growth = r.max_growth;
    c.guard_tripped = r.guard_tripped;
    const auto w = runtime::encode(c, frame_);
    capsules_.write(&w);
    if (true_radii) {
      c.body = r.true_radii;
      const auto wt = runtime::encode(c, frame_);
      true_radii_.write(&wt);
    }
    const auto ws = runtime::encode(skeleton_sample(t, r.fused), frame_);
    skeleton_.write(&ws);
  }
  bool matched() const {
    return capsules_.matched() > 0 && true_radii_.matched() > 0 && skeleton_.matched() > 0;
  }
  std::uint64_t written() const { return capsules_.written(); }
  std::uint64_t errors() const {
    return capsules_.errors() + true_radii_.errors() + skeleton_.errors();
  }

 private:
  std::string frame_ = kNodeBaseFrame;
  runtime::DdsWriter capsules_, true_radii_, skeleton_;
};

bool wait_until_true(const std::function<bool()>& done, double seconds) {
  const auto end = Clock::now() + std::chrono::duration<double>(seconds);
  while (!done()) {
    if (Clock::now() > end) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return true;
}

int run_lockstep(const Scenario& s, const NodeOptions& o, const runtime::DdsParticipant& p,
                 std::ostream& log) {
  const SafetyScenario& sc = s.safety;
  const SafetyHumanModels models = safety_human_models(sc);
  runtime::DdsReader ticks(p, tandem_msgs_msg_dds__SimTick__desc, kNodeTickTopic, node_qos(o));
  TrackingPublisher pub(p, o);
  if (!wait_until_true([&] { return ticks.matched() > 0 && pub.matched(); }, o.wait)) {
    log << fmt::format("tandem node tracking: no control node (--lockstep) within {:g} s\n",
                       o.wait);
    return 1;
  }
  std::unique_ptr<TrackingRun> run;
  long current = -1;
  std::uint64_t answered = 0;
  TrackedPerson r;
  bool end = false;
  auto last = Clock::now();
  while (!end) {
    const int n = ticks.take(
        [&](const void* w) {
          runtime::SimTickSample t;
          if (end || runtime::decode(*static_cast<const tandem_msgs_msg_dds__SimTick_*>(w), t) !=
                         runtime::WireCheck::ok)
            return;
          if (t.end) {
            end = true;
            return;
          }
          if (static_cast<long>(t.run) != current) {
            run = std::make_unique<TrackingRun>(sc, models, t.seed, t.true_radii);
            current = static_cast<long>(t.run);
            log << fmt::format("tandem node tracking: run {} (person {})\n", t.run, t.seed)
                << std::flush;
          }
          run->step(t.time, t.index, sc.filter.period, r);
          pub.publish(t.time, r, t.true_radii);
          ++answered;
        },
        0.1);
    if (n > 0) last = Clock::now();
    if (!end && ticks.matched() == 0) {
      log << fmt::format("tandem node tracking: the control node went away after {} periods\n",
                         answered);
      return 1;
    }
    if (!end && std::chrono::duration<double>(Clock::now() - last).count() > o.answer_timeout) {
      log << fmt::format("tandem node tracking: no tick for {:g} s after {} periods\n",
                         o.answer_timeout, answered);
      return 1;
    }
  }
  log << fmt::format("tandem node tracking: lock-step done, {} periods answered, {} write errors\n",
                     answered, pub.errors());
  return 0;
}

int run_realtime(const Scenario& s, const NodeOptions& o, const runtime::DdsParticipant& p,
                 std::ostream& log) {
  const SafetyScenario& sc = s.safety;
  const SafetyHumanModels models = safety_human_models(sc);
  bool true_radii = false;
  for (const auto& m : sc.methods) true_radii |= parse_safety_method(m) == SafetyMethod::ssm;
  runtime::DdsMailbox<rosgraph_msgs_msg_dds__Clock_, runtime::ClockSample> clock(
      p, rosgraph_msgs_msg_dds__Clock__desc, "rt/clock");
  TrackingPublisher pub(p, o);
  TrackingRun run(sc, models, s.cell.seed, true_radii);
  TrackedPerson r;
  runtime::ClockSample now;
  if (!wait_until_true([&] { return clock.read(now); }, o.wait)) {
    log << fmt::format("tandem node tracking: no rt/clock within {:g} s (is `tandem node "
                       "control` running on the same domain?)\n",
                       o.wait);
    return 1;
  }
  log << fmt::format("tandem node tracking: following rt/clock from t = {:.3f} s (person {})\n",
                     now.stamp, s.cell.seed)
      << std::flush;
  double last = -1.0;
  std::int64_t index = 0;
  auto seen = Clock::now();
  for (;;) {
    if (clock.read(now) && now.stamp > last) {
      run.step(now.stamp, index++, sc.filter.period, r);
      pub.publish(now.stamp, r, true_radii);
      last = now.stamp;
      seen = Clock::now();
    } else if (std::chrono::duration<double>(Clock::now() - seen).count() > 2.0) {
      break;
    } else {
      std::this_thread::sleep_for(std::chrono::microseconds(500));
    }
  }
  log << fmt::format("tandem node tracking: rt/clock stopped at t = {:.3f} s; {} outputs, {} "
                     "write errors\n",
                     last, index, pub.errors());
  return 0;
}

}  // namespace

int run_tracking_node(const Scenario& s, const NodeOptions& o, std::ostream& log) {
  check(o);
  if (s.type != "safety")
    throw ConfigError(s.source_file.string(), "type", s.type,
                      "a safety scenario (tandem node runs the safety cell)");
  const runtime::DdsParticipant p(node_dds_params(o));
  return o.lockstep ? run_lockstep(s, o, p, log) : run_realtime(s, o, p, log);
}

}  // namespace tandem::app
