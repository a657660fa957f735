#pragma once
/// Task model of a collaborative assembly (thesis sec. 7.3.2): tasks, precedences, workers
/// (humans, robots), which worker can do which task, how long it takes and what it costs.
///
/// Cost of task i on worker w (the p_iw of eq. 7.1):
///
///   p_iw = W_jq * job_quality_iw + W_ac * agent_capability_iw + W_ec * economic_cost_iw
///        + W_pq * production_quality_iw
///
/// Each factor is a dimensionless penalty in [0, 1] (0 = best: ergonomic, well suited, cheap,
/// no defect risk); the weights W are in seconds, so p_iw is a time-equivalent cost that adds
/// to the cycle time c in the objective of eq. 7.1 (see docs/scheduling.md).

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "tandem/core/config.hpp"

namespace tandem::scheduling {

enum class WorkerKind { human, robot };

/// "human" / "robot".
const char* to_string(WorkerKind k) noexcept;

struct Worker {
  std::string name;
  WorkerKind kind = WorkerKind::human;
};

/// Longest task duration and largest cost weight a model may give, s. The layer-1 MILP's
/// big-M is the sum of the durations; beyond this its numbers lose the precision the solver's
/// tolerances need (elevator panel with one task at 1e17 s: CBC found no plan).
inline constexpr double kMaxTaskSeconds = 1e6;

/// Weights of the cost factors, s per unit penalty.
struct CostWeights {
  double job_quality = 10.0;
  double agent_capability = 10.0;
  double economic_cost = 5.0;
  double production_quality = 10.0;
  template <class V>
  void visit(V& v) {
    v("job_quality", job_quality, Range::closed(0.0, kMaxTaskSeconds), "s");
    v("agent_capability", agent_capability, Range::closed(0.0, kMaxTaskSeconds), "s");
    v("economic_cost", economic_cost, Range::closed(0.0, kMaxTaskSeconds), "s");
    v("production_quality", production_quality, Range::closed(0.0, kMaxTaskSeconds), "s");
  }
};

/// Dimensionless penalties in [0, 1] of doing one task on one worker (0 = best).
struct CostFactors {
  double job_quality = 0.0;         ///< ergonomics / strain of the job for this worker
  double agent_capability = 0.0;    ///< how poorly the worker's skills suit the task
  double economic_cost = 0.0;       ///< running cost of the worker for this task, normalised
  double production_quality = 0.0;  ///< risk of a defect when this worker does it
};

/// One worker's way of doing one task.
struct TaskOption {
  double duration = 0.0;  ///< nominal duration t_iw, s, in (0, kMaxTaskSeconds]
  CostFactors factors;
};

struct Task {
  std::string name;
  std::string description;
  std::vector<int> predecessors;  ///< indices of the tasks that must end before this starts (P_i)
  /// One entry per worker (index as in TaskModel::workers); empty = that worker cannot do it.
  std::vector<std::optional<TaskOption>> options;
  /// Workspace zone ("" = none). A robot does not start a task in the zone a person works in.
  std::string zone;
};

struct TaskModel {
  std::string name;
  std::string description;
  std::string source_file;  ///< for messages ("" when built in code)
  std::vector<Worker> workers;
  std::vector<Task> tasks;
  CostWeights weights;

  int task_count() const noexcept { return static_cast<int>(tasks.size()); }
  int worker_count() const noexcept { return static_cast<int>(workers.size()); }
  bool can_do(int task, int worker) const noexcept {
    return tasks[static_cast<std::size_t>(task)]
        .options[static_cast<std::size_t>(worker)]
        .has_value();
  }
  /// t_iw, s; requires can_do(task, worker).
  double duration(int task, int worker) const noexcept {
    return tasks[static_cast<std::size_t>(task)]
        .options[static_cast<std::size_t>(worker)]
        ->duration;
  }
  /// p_iw (s-equivalent, see the file comment); requires can_do(task, worker).
  double cost(int task, int worker) const noexcept;
  /// Index of a task by name, -1 if none.
  int task_index(const std::string& name) const noexcept;
  /// Index of a worker by name, -1 if none.
  int worker_index(const std::string& name) const noexcept;
  /// reach[i][j] true when task j must (transitively) end before task i starts.
  /// Requires an acyclic model.
  std::vector<std::vector<char>> transitive_predecessors() const;
};

/// Loads a task model file (format: docs/scheduling.md); throws ConfigError with the file, key
/// and task names on any problem, including the checks of validate_task_model().
TaskModel load_task_model(const std::filesystem::path& path);
/// Same from text; `name` stands for the file name in messages.
TaskModel parse_task_model(const std::string& text, const std::string& name);

/// Checks a model (loaded or built in code): at least one worker and one task, unique names,
/// predecessors that exist, no precedence cycle, every task doable by someone, every duration
/// > 0 and finite, factors in [0, 1]. Throws ConfigError naming the tasks concerned.
void validate_task_model(const TaskModel& m);

}  // namespace tandem::scheduling
