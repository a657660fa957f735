#include "tandem/app/run_mcap.hpp"

#include <cmath>
#include <optional>

#include <fmt/format.h>

#include "tandem/app/scene_log.hpp"
#include "tandem/model/capsule_cover.hpp"

namespace tandem::app {

namespace {

std::optional<std::size_t> find_column(const runtime::Recorder& r, const std::string& name) {
  const auto& c = r.channels();
  for (std::size_t i = 0; i < c.size(); ++i)
    if (c[i] == name) return i;
  return std::nullopt;
}

/// 50 Hz frames of the robot (or its tip) from the signals rows.
void add_scene(RunLog& log, const Scenario& s, const runtime::Recorder& signals) {
  const model::RobotDescription& robot = s.robot_description;
  const int dof = static_cast<int>(robot.joints.size());
  std::vector<std::size_t> q_cols;
  for (int j = 0; j < dof; ++j)
    if (auto c = find_column(signals, fmt::format("q_{}", j + 1))) q_cols.push_back(*c);
  const auto tx = find_column(signals, "tcp_x"), ty = find_column(signals, "tcp_y"), tz = find_column(signals, "tcp_z");
  const bool with_q = dof > 0 && q_cols.size() == static_cast<std::size_t>(dof);
  if (!with_q && !(tx && ty && tz)) return;
  // The safety layer's robot: the description's link capsules and the tool's covering capsules.
  std::optional<model::Kinematics> kin;
  std::vector<safety::RobotCapsuleSpec> tool;
  if (with_q) {
    kin.emplace(robot, robot.flange_to_tool_mount() * (s.tool_description ? s.tool_description->tcp : Pose()));
    if (s.tool_description)
      for (const auto& c : model::covering_capsules(*s.tool_description, robot.flange * robot.flange_to_tool_mount()))
        tool.push_back({kin->dof() - 1, c});
  }
  SceneLog frames(log, kin ? &*kin : nullptr, tool, NAN);
  const std::size_t t = signals.channel("t");
  PeriodPicker every(0.02);  // 50 Hz frames
  JointVec q(with_q ? dof : 0);
  for (std::size_t i = 0; i < signals.rows(); ++i) {
    const double time = signals.at(i, t);
    if (!every.take(time)) continue;
    for (std::size_t j = 0; j < q_cols.size() && with_q; ++j) q[static_cast<Eigen::Index>(j)] = signals.at(i, q_cols[j]);
    const Vec3 tip = (tx && ty && tz) ? Vec3(signals.at(i, *tx), signals.at(i, *ty), signals.at(i, *tz)) : Vec3::Zero();
    if (with_q ? !q.allFinite() : !tip.allFinite()) continue;
    frames.add(time, q, tip);
  }
}

}  // namespace

void add_run_sources(RunLog& log, const Scenario& s, const RunMcapSources& sources) {
  log.set_metadata("scenario", s.name);
  log.set_metadata("seed", std::to_string(s.cell.seed));
  if (sources.events != nullptr) log.add_events(*sources.events);
  if (sources.signals != nullptr) {
    log.add_signals(*sources.signals, sources.interaction);
    add_scene(log, s, *sources.signals);
  }
}

std::uint64_t write_run_mcap(const std::filesystem::path& folder, const Scenario& s, const RunMcapSources& sources) {
  RunLog log;
  add_run_sources(log, s, sources);
  return log.write_mcap(folder / "run.mcap");
}

}  // namespace tandem::app
