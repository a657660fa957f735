#include "tandem/app/tracking_link.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include <fmt/format.h>

namespace tandem::app {

namespace {

using Clock = std::chrono::steady_clock;

bool same_stamp(const builtin_interfaces_msg_dds__Time_& a,
                const builtin_interfaces_msg_dds__Time_& b) noexcept {
  return a.sec == b.sec && a.nanosec == b.nanosec;
}

/// The fused skeleton's joints as the ground-truth figures read them (positions, validity).
void to_fused(const runtime::SkeletonSample& k, estimation::FusedSkeleton& f) noexcept {
  f.stamp = k.stamp;
  for (std::size_t j = 0; j < k.position.size(); ++j) {
    f.joints[j].position = k.position[j];
    f.joints[j].valid = k.valid[j];
  }
}

void to_person(const runtime::BodyCapsulesSample& c, TrackedPerson& p) noexcept {
  p.body = c.body;
  p.known = c.known;
  p.guarded_parts = c.guarded_parts;
  p.max_growth = c.max_growth;
  p.guard_tripped = c.guard_tripped;
}

}  // namespace

/// Lock-step: tick out, then the answers stamped with it in (waiting, simulated time).
class TrackingLink::LockstepStage final : public runtime::Stage {
 public:
  LockstepStage(TrackingLink& link, const SafetyRunInfo& run, runtime::Latest<TrackedPerson>& out)
      : link_(link), run_(run), out_(out) {}
  const char* name() const noexcept override { return "tracking_link"; }

  void update(runtime::Cycle& c) noexcept override {
    person_.time = c.time;
    if (link_.failed_) return unknown();
    runtime::SimTickSample t;
    t.time = c.time;
    t.index = c.index;
    t.run = static_cast<std::uint32_t>(run_.run);
    t.seed = run_.seed;
    t.true_radii = run_.true_radii;
    const auto tick = runtime::encode(t);
    if (!link_.tick_->write(&tick)) return fail(c.time, "the tick could not be written");
    const auto start = Clock::now();
    const auto deadline =
        start + std::chrono::duration_cast<Clock::duration>(
                    std::chrono::duration<double>(link_.o_.answer_timeout));
    runtime::BodyCapsulesSample caps;
    runtime::SkeletonSample skeleton;
    if (!take(*link_.capsules_reader_, tick.clock, caps, deadline))
      return fail(c.time, "no body capsules");
    if (run_.true_radii) {
      runtime::BodyCapsulesSample true_radii;
      if (!take(*link_.true_radii_reader_, tick.clock, true_radii, deadline))
        return fail(c.time, "no true-radii capsules");
      person_.true_radii = true_radii.body;
      person_.true_radii.stamp = c.time;
    }
    if (!take(*link_.skeleton_reader_, tick.clock, skeleton, deadline))
      return fail(c.time, "no fused skeleton");
    const double waited = std::chrono::duration<double>(Clock::now() - start).count();
    link_.wait_total_ += waited;
    link_.wait_max_ = std::max(link_.wait_max_, waited);
    ++link_.answers_;
    to_person(caps, person_);
    person_.body.stamp = c.time;  // the exact double (the wire's stamp is rounded to ns)
    to_fused(skeleton, person_.fused);
    person_.fused.stamp = c.time;
    out_.write(person_);
  }

 private:
  /// Takes samples of `reader` until the one stamped `want` (earlier ones: counted as stale).
  template <class Wire, class Plain>
  bool take_one(runtime::DdsReader& reader, const builtin_interfaces_msg_dds__Time_& want,
                Plain& out, Clock::time_point deadline) noexcept {
    bool found = false;
    while (!found && Clock::now() < deadline) {
      reader.take(
          [&](const void* p) {
            const auto& w = *static_cast<const Wire*>(p);
            if (found || !same_stamp(w.header.stamp, want)) {
              ++link_.stale_;
              return;
            }
            if (runtime::decode(w, out) == runtime::WireCheck::ok)
              found = true;
            else
              ++link_.malformed_;
          },
          0.05);
    }
    return found;
  }
  bool take(runtime::DdsReader& r, const builtin_interfaces_msg_dds__Time_& want,
            runtime::BodyCapsulesSample& out, Clock::time_point deadline) noexcept {
    return take_one<tandem_msgs_msg_dds__BodyCapsules_>(r, want, out, deadline);
  }
  bool take(runtime::DdsReader& r, const builtin_interfaces_msg_dds__Time_& want,
            runtime::SkeletonSample& out, Clock::time_point deadline) noexcept {
    return take_one<tandem_msgs_msg_dds__SkeletonFused_>(r, want, out, deadline);
  }
  void fail(double t, const char* what) noexcept {
    link_.failed_ = true;
    std::snprintf(link_.failure_.data(), link_.failure_.size(),
                  "lock-step: %s from the tracking node for t = %.3f s (run %d) within %g s", what,
                  t, run_.run, link_.o_.answer_timeout);
    unknown();
  }
  void unknown() noexcept {
    person_.known = false;
    out_.write(person_);
  }

  TrackingLink& link_;
  SafetyRunInfo run_;
  runtime::Latest<TrackedPerson>& out_;
  TrackedPerson person_;
};

/// Real-time mode: the newest samples, wait-free; unknown when stale or the writers are gone.
class TrackingLink::RealtimeStage final : public runtime::Stage {
 public:
  RealtimeStage(TrackingLink& link, runtime::Latest<TrackedPerson>& out)
      : link_(link), out_(out), stale_after_(link.s_.fusion.camera_timeout) {}
  const char* name() const noexcept override { return "tracking_link"; }

  void update(runtime::Cycle& c) noexcept override {
    runtime::BodyCapsulesSample caps;
    if (link_.capsules_->read(caps)) {
      to_person(caps, person_);
      person_.time = caps.stamp;
      have_ = true;
    }
    runtime::BodyCapsulesSample true_radii;
    if (link_.true_radii_->read(true_radii)) person_.true_radii = true_radii.body;
    runtime::SkeletonSample skeleton;
    if (link_.skeleton_->read(skeleton)) to_fused(skeleton, person_.fused);
    const bool alive = link_.alive_.load(std::memory_order_acquire) > 0;
    const bool fresh = have_ && c.time - person_.time <= stale_after_;
    const bool lost = !alive || !fresh;
    if (lost != lost_) {
      link_.add_event({c.time, lost, have_ ? person_.time : NAN, alive});
      lost_ = lost;
    }
    out_person_ = person_;
    if (lost) out_person_.known = false;
    out_.write(out_person_);
  }

 private:
  TrackingLink& link_;
  runtime::Latest<TrackedPerson>& out_;
  double stale_after_;
  TrackedPerson person_, out_person_;
  bool have_ = false, lost_ = false;
};

TrackingLink::TrackingLink(const runtime::DdsParticipant& participant, const SafetyScenario& s,
                           const NodeOptions& o)
    : s_(s), o_(o) {
  const runtime::DdsQosSpec qos = node_qos(o);
  if (o.lockstep) {
    tick_ = std::make_unique<runtime::DdsWriter>(participant, tandem_msgs_msg_dds__SimTick__desc,
                                                 kNodeTickTopic, qos);
    capsules_reader_ = std::make_unique<runtime::DdsReader>(
        participant, tandem_msgs_msg_dds__BodyCapsules__desc, kNodeCapsulesTopic, qos);
    true_radii_reader_ = std::make_unique<runtime::DdsReader>(
        participant, tandem_msgs_msg_dds__BodyCapsules__desc, kNodeTrueRadiiTopic, qos);
    skeleton_reader_ = std::make_unique<runtime::DdsReader>(
        participant, tandem_msgs_msg_dds__SkeletonFused__desc, kNodeSkeletonTopic, qos);
    return;
  }
  capsules_ = std::make_unique<CapsulesMailbox>(
      participant, tandem_msgs_msg_dds__BodyCapsules__desc, kNodeCapsulesTopic, qos);
  true_radii_ = std::make_unique<CapsulesMailbox>(
      participant, tandem_msgs_msg_dds__BodyCapsules__desc, kNodeTrueRadiiTopic, qos);
  skeleton_ = std::make_unique<runtime::SkeletonMailbox>(
      participant, tandem_msgs_msg_dds__SkeletonFused__desc, kNodeSkeletonTopic, qos);
  // Liveliness is a DDS status: read here, every 5 ms, never by the loop.
  watcher_ = std::thread([this] {
    while (!stop_.load(std::memory_order_acquire)) {
      alive_.store(capsules_->writers_alive(), std::memory_order_release);
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
  });
}

TrackingLink::~TrackingLink() {
  stop_.store(true, std::memory_order_release);
  if (watcher_.joinable()) watcher_.join();
}

std::unique_ptr<runtime::Stage> TrackingLink::make_stage(const SafetyRunInfo& run,
                                                         runtime::Latest<TrackedPerson>& out) {
  if (o_.lockstep) return std::make_unique<LockstepStage>(*this, run, out);
  return std::make_unique<RealtimeStage>(*this, out);
}

void TrackingLink::wait_for_tracking() const {
  const auto end = Clock::now() + std::chrono::duration<double>(o_.wait);
  const auto missing = [&]() -> std::string {
    if (o_.lockstep) {
      if (tick_->matched() == 0) return "a reader of rt/tandem/sim_tick";
      if (capsules_reader_->matched() == 0) return "a writer of rt/tandem/body_capsules";
      if (true_radii_reader_->matched() == 0) return "a writer of rt/tandem/body_capsules_true_radii";
      if (skeleton_reader_->matched() == 0) return "a writer of rt/tandem/skeleton_fused";
      return "";
    }
    // Matched, not alive: the tracking node writes only once this node's clock runs.
    if (capsules_->reader().matched() == 0) return "a writer of rt/tandem/body_capsules";
    return "";
  };
  for (std::string m = missing(); !m.empty(); m = missing()) {
    if (Clock::now() > end)
      throw std::runtime_error(fmt::format(
          "tandem node control: no tracking node within {:g} s ({} missing; is `tandem node "
          "tracking` running on the same domain{}?)",
          o_.wait, m, o_.lockstep ? " with --lockstep" : ""));
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

void TrackingLink::end() {
  if (!tick_) return;
  runtime::SimTickSample t;
  t.end = true;
  const auto w = runtime::encode(t);
  tick_->write(&w);
  // Reliable: give the tracking node the end before this process (and its writer) goes.
  const auto deadline = Clock::now() + std::chrono::seconds(2);
  while (tick_->matched() > 0 && Clock::now() < deadline) {
    if (dds_wait_for_acks(tick_->handle(), DDS_MSECS(100)) == DDS_RETCODE_OK) break;
  }
}

void TrackingLink::add_event(const TrackingLinkEvent& e) noexcept {
  if (event_count_ < events_.size())
    events_[event_count_++] = e;
  else
    ++events_dropped_;
}

nlohmann::json TrackingLink::summary() const {
  nlohmann::json j = {{"mode", o_.lockstep ? "lockstep" : "realtime"}, {"lease_s", o_.lease}};
  if (o_.lockstep) {
    j["answers"] = answers_;
    j["stale_samples"] = stale_;
    j["malformed_samples"] = malformed_;
    j["answer_wait_mean_ms"] = answers_ ? 1e3 * wait_total_ / static_cast<double>(answers_) : 0.0;
    j["answer_wait_max_ms"] = 1e3 * wait_max_;
    if (failed_) j["failure"] = failure();
    return j;
  }
  j["capsules_accepted"] = capsules_->accepted();
  j["capsules_malformed"] = capsules_->malformed();
  j["liveliness_lost"] = capsules_->reader().liveliness_lost();
  j["stale_after_s"] = s_.fusion.camera_timeout;
  nlohmann::json ev = nlohmann::json::array();
  for (std::size_t i = 0; i < event_count_; ++i) {
    const TrackingLinkEvent& e = events_[i];
    ev.push_back({{"t", e.time},
                  {"lost", e.lost},
                  {"last_stamp", std::isfinite(e.last_stamp) ? nlohmann::json(e.last_stamp)
                                                             : nlohmann::json(nullptr)},
                  {"writers_alive", e.writers_alive}});
  }
  j["events"] = ev;
  j["events_dropped"] = events_dropped_;
  return j;
}

}  // namespace tandem::app
