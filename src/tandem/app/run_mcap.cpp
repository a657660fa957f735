#include "tandem/app/run_mcap.hpp"

#include <cmath>
#include <optional>
#include <stdexcept>

#include <fmt/format.h>

#include "tandem/app/scene_log.hpp"
#include "tandem/model/capsule_cover.hpp"

namespace tandem::app {

namespace {

std::optional<std::size_t> find_column(const std::vector<std::string>& c, const std::string& name) {
  for (std::size_t i = 0; i < c.size(); ++i)
    if (c[i] == name) return i;
  return std::nullopt;
}

std::size_t time_column(const std::vector<std::string>& c) {
  if (auto t = find_column(c, "t")) return *t;
  throw std::out_of_range("signals: no column 't'");
}

}  // namespace

SignalsScene::SignalsScene(RunLog& log, const Scenario& s, const std::vector<std::string>& columns)
    : t_(time_column(columns)), every_(0.02) {
  const model::RobotDescription& robot = s.robot_description;
  const int dof = static_cast<int>(robot.joints.size());
  for (int j = 0; j < dof; ++j)
    if (auto c = find_column(columns, fmt::format("q_{}", j + 1))) q_cols_.push_back(*c);
  tx_ = find_column(columns, "tcp_x"), ty_ = find_column(columns, "tcp_y"), tz_ = find_column(columns, "tcp_z");
  with_q_ = dof > 0 && q_cols_.size() == static_cast<std::size_t>(dof);
  if (!with_q_ && !(tx_ && ty_ && tz_)) return;
  // The safety layer's robot: the description's link capsules and the tool's covering capsules.
  std::vector<safety::RobotCapsuleSpec> tool;
  if (with_q_) {
    kin_.emplace(robot, robot.flange_to_tool_mount() * (s.tool_description ? s.tool_description->tcp : Pose()));
    if (s.tool_description)
      for (const auto& c : model::covering_capsules(*s.tool_description, robot.flange * robot.flange_to_tool_mount()))
        tool.push_back({kin_->dof() - 1, c});
  }
  q_.resize(with_q_ ? dof : 0);
  frames_ = std::make_unique<SceneLog>(log, kin_ ? &*kin_ : nullptr, tool, NAN);
}

SignalsScene::~SignalsScene() = default;

void SignalsScene::row(const runtime::Recorder& signals, std::size_t i) {
  if (!frames_) return;
  const double time = signals.at(i, t_);
  if (!every_.take(time)) return;
  for (std::size_t j = 0; j < q_cols_.size() && with_q_; ++j) q_[static_cast<Eigen::Index>(j)] = signals.at(i, q_cols_[j]);
  const Vec3 tip = (tx_ && ty_ && tz_) ? Vec3(signals.at(i, *tx_), signals.at(i, *ty_), signals.at(i, *tz_)) : Vec3::Zero();
  if (with_q_ ? !q_.allFinite() : !tip.allFinite()) return;
  frames_->add(time, q_, tip);
}

void add_run_sources(RunLog& log, const Scenario& s, const RunMcapSources& sources) {
  log.set_metadata("scenario", s.name);
  log.set_metadata("seed", std::to_string(s.cell.seed));
  if (sources.events != nullptr) log.add_events(*sources.events);
  if (sources.signals != nullptr) {
    log.add_signals(*sources.signals, sources.interaction);
    SignalsScene scene(log, s, sources.signals->channels());
    for (std::size_t i = 0; i < sources.signals->rows(); ++i) scene.row(*sources.signals, i);
  }
}

std::uint64_t write_run_mcap(const std::filesystem::path& folder, const Scenario& s, const RunMcapSources& sources) {
  RunLog log;
  add_run_sources(log, s, sources);
  return log.write_mcap(folder / "run.mcap");
}

}  // namespace tandem::app
