#include "tandem/app/monitor_node.hpp"

#include <chrono>
#include <cmath>
#include <ostream>
#include <thread>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "tandem/app/tracking_link.hpp"
#include "tandem/core/config.hpp"
#include "tandem/runtime/dds_mailbox.hpp"

namespace tandem::app {

int run_monitor_node(const NodeOptions& n, const MonitorOptions& m, std::ostream& out) {
  if (!(m.seconds > 0.0) || !std::isfinite(m.seconds))
    throw ConfigError("tandem node monitor", "--seconds", fmt::format("{}", m.seconds),
                      "a finite number > 0");
  const runtime::DdsParticipant p(node_dds_params(n));
  const runtime::DdsQosSpec qos = runtime::DdsQosSpec::state();
  runtime::DdsMailbox<rosgraph_msgs_msg_dds__Clock_, runtime::ClockSample> clock(
      p, rosgraph_msgs_msg_dds__Clock__desc, "rt/clock", qos);
  runtime::JointStateMailbox joints(p, sensor_msgs_msg_dds__JointState__desc, "rt/joint_states",
                                    qos);
  CapsulesMailbox capsules(p, tandem_msgs_msg_dds__BodyCapsules__desc, kNodeCapsulesTopic, qos);
  runtime::SkeletonMailbox skeleton(p, tandem_msgs_msg_dds__SkeletonFused__desc,
                                    kNodeSkeletonTopic, qos);
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  std::uint64_t last_joints = 0, last_capsules = 0, last_skeleton = 0;
  runtime::ClockSample now;
  runtime::BodyCapsulesSample person;
  bool have_clock = false, have_person = false;
  for (int k = 1; k <= static_cast<int>(std::ceil(m.seconds)); ++k) {
    std::this_thread::sleep_until(start + std::chrono::seconds(k));
    have_clock |= clock.read(now);
    have_person |= capsules.read(person);
    const std::uint64_t j = joints.accepted(), c = capsules.accepted(), s = skeleton.accepted();
    const double wall = std::chrono::duration<double>(Clock::now() - start).count();
    // Known only on this second's capsules: the last sample of a dead node says nothing now.
    const bool known = have_person && person.known && c > last_capsules;
    const std::uint64_t malformed =
        joints.malformed() + capsules.malformed() + skeleton.malformed() + clock.malformed();
    if (m.json) {
      out << nlohmann::json{{"wall_s", wall},
                            {"cell_time_s", have_clock ? nlohmann::json(now.stamp) : nullptr},
                            {"joint_states_per_s", j - last_joints},
                            {"capsules_per_s", c - last_capsules},
                            {"skeleton_per_s", s - last_skeleton},
                            {"person_known", known},
                            {"capsules_writers_alive", capsules.writers_alive()},
                            {"joint_states_writers_alive", joints.writers_alive()},
                            {"malformed", malformed}}
                 .dump()
          << std::endl;
    } else {
      out << fmt::format(
                 "{:6.1f} s  cell {:>8}  joint_states {:>5}/s  capsules {:>5}/s  skeleton {:>5}/s  "
                 "person {:<7}  writers alive: capsules {} joint_states {}  malformed {}",
                 wall, have_clock ? fmt::format("{:.3f} s", now.stamp) : "-", j - last_joints,
                 c - last_capsules, s - last_skeleton,
                 !have_person ? "-" : (known ? "known" : "unknown"),
                 capsules.writers_alive(), joints.writers_alive(), malformed)
          << std::endl;
    }
    last_joints = j, last_capsules = c, last_skeleton = s;
  }
  return 0;
}

}  // namespace tandem::app
