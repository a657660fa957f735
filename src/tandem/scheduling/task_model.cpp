#include "tandem/scheduling/task_model.hpp"

#include <cmath>
#include <map>

#include <fmt/format.h>

namespace tandem::scheduling {

const char* to_string(WorkerKind k) noexcept { return k == WorkerKind::human ? "human" : "robot"; }

double TaskModel::cost(int task, int worker) const noexcept {
  const CostFactors& f =
      tasks[static_cast<std::size_t>(task)].options[static_cast<std::size_t>(worker)]->factors;
  return weights.job_quality * f.job_quality + weights.agent_capability * f.agent_capability +
         weights.economic_cost * f.economic_cost +
         weights.production_quality * f.production_quality;
}

int TaskModel::task_index(const std::string& n) const noexcept {
  for (std::size_t i = 0; i < tasks.size(); ++i)
    if (tasks[i].name == n) return static_cast<int>(i);
  return -1;
}

int TaskModel::worker_index(const std::string& n) const noexcept {
  for (std::size_t i = 0; i < workers.size(); ++i)
    if (workers[i].name == n) return static_cast<int>(i);
  return -1;
}

std::vector<std::vector<char>> TaskModel::transitive_predecessors() const {
  const std::size_t n = tasks.size();
  std::vector<std::vector<char>> reach(n, std::vector<char>(n, 0));
  // Depth-first closure per task; the model is acyclic, so memoised recursion terminates.
  std::vector<char> done(n, 0);
  auto visit = [&](auto&& self, std::size_t i) -> void {
    if (done[i]) return;
    for (int p : tasks[i].predecessors) {
      const auto pj = static_cast<std::size_t>(p);
      self(self, pj);
      reach[i][pj] = 1;
      for (std::size_t k = 0; k < n; ++k)
        if (reach[pj][k]) reach[i][k] = 1;
    }
    done[i] = 1;
  };
  for (std::size_t i = 0; i < n; ++i) visit(visit, i);
  return reach;
}

namespace {

std::string origin(const TaskModel& m) {
  return !m.source_file.empty() ? m.source_file : (m.name.empty() ? "TaskModel" : m.name);
}

/// A precedence cycle as "a -> b -> a", or "" when there is none.
std::string find_cycle(const TaskModel& m) {
  const std::size_t n = m.tasks.size();
  std::vector<int> state(n, 0);  // 0 new, 1 on the stack, 2 finished
  std::vector<int> stack;
  std::string cycle;
  auto dfs = [&](auto&& self, int i) -> bool {
    state[static_cast<std::size_t>(i)] = 1;
    stack.push_back(i);
    for (int p : m.tasks[static_cast<std::size_t>(i)].predecessors) {
      if (p < 0 || static_cast<std::size_t>(p) >= n) continue;
      if (state[static_cast<std::size_t>(p)] == 1) {
        // The stack from p to i, closed by p: edges go from a task to its predecessor, so
        // print it reversed to read in execution order ("a -> b": a before b).
        std::vector<int> c;
        for (auto it = stack.rbegin(); it != stack.rend(); ++it) {
          c.push_back(*it);
          if (*it == p) break;
        }
        std::string s;
        for (auto it = c.begin(); it != c.end(); ++it)
          s += fmt::format("'{}' -> ", m.tasks[static_cast<std::size_t>(*it)].name);
        s += fmt::format("'{}'", m.tasks[static_cast<std::size_t>(c.front())].name);
        cycle = s;
        return true;
      }
      if (state[static_cast<std::size_t>(p)] == 0 && self(self, p)) return true;
    }
    stack.pop_back();
    state[static_cast<std::size_t>(i)] = 2;
    return false;
  };
  for (std::size_t i = 0; i < n; ++i)
    if (state[i] == 0 && dfs(dfs, static_cast<int>(i))) return cycle;
  return {};
}

double factor(const ConfigNode& n, const char* key) { return n.number(key, 0.0, Range::any()); }

void check_factor(const ConfigNode& n, const char* key, double v, const std::string& task,
                  const std::string& worker) {
  if (!(v >= 0.0 && v <= 1.0))
    n.fail(key, n.value_text(key),
           fmt::format("a penalty in [0, 1] (task '{}' on worker '{}')", task, worker));
}

}  // namespace

void validate_task_model(const TaskModel& m) {
  const std::string f = origin(m);
  if (m.workers.empty()) throw ConfigError(f, "workers", "none", "at least one worker");
  if (m.tasks.empty()) throw ConfigError(f, "tasks", "none", "at least one task");
  std::map<std::string, int> seen;
  for (const auto& w : m.workers)
    if (w.name.empty() || !seen.emplace(w.name, 0).second)
      throw ConfigError(f, "workers", w.name, "unique, non-empty worker names");
  seen.clear();
  for (const auto& t : m.tasks)
    if (t.name.empty() || !seen.emplace(t.name, 0).second)
      throw ConfigError(f, "tasks", t.name, "unique, non-empty task names");
  validate_params(m.weights, f + " weights");
  for (std::size_t i = 0; i < m.tasks.size(); ++i) {
    const Task& t = m.tasks[i];
    const std::string key = fmt::format("tasks[{}] '{}'", i, t.name);
    if (t.options.size() != m.workers.size())
      throw ConfigError(f, key + ".by", fmt::format("{} entries", t.options.size()),
                        fmt::format("one entry per worker ({})", m.workers.size()));
    bool any = false;
    for (std::size_t w = 0; w < t.options.size(); ++w) {
      if (!t.options[w]) continue;
      any = true;
      const double d = t.options[w]->duration;
      if (!(d > 0.0 && d <= kMaxTaskSeconds))
        throw ConfigError(f, key + ".by." + m.workers[w].name + ".duration", fmt::format("{}", d),
                          fmt::format("a duration > 0 s, at most {:g} s (task '{}' on worker '{}')",
                                      kMaxTaskSeconds, t.name, m.workers[w].name));
      const CostFactors& c = t.options[w]->factors;
      for (double v : {c.job_quality, c.agent_capability, c.economic_cost, c.production_quality})
        if (!(v >= 0.0 && v <= 1.0))
          throw ConfigError(f, key + ".by." + m.workers[w].name, fmt::format("{}", v),
                            fmt::format("cost factors in [0, 1] (task '{}')", t.name));
    }
    if (!any)
      throw ConfigError(f, key + ".by", "no worker",
                        fmt::format("at least one worker able to do task '{}'", t.name));
    for (int p : t.predecessors)
      if (p < 0 || p >= m.task_count() || static_cast<std::size_t>(p) == i)
        throw ConfigError(f, key + ".after", fmt::format("{}", p),
                          fmt::format("indices of other tasks (task '{}')", t.name));
  }
  if (const std::string c = find_cycle(m); !c.empty())
    throw ConfigError(f, "tasks", c, "precedences without a cycle (these tasks form one)");
}

namespace {

TaskModel read_task_model(const ConfigNode& root) {
  TaskModel m;
  m.source_file = root.file();
  m.name = root.text("name");
  m.description = root.text("description", "");
  if (auto w = root.find("weights")) read_params(*w, m.weights);

  const ConfigNode workers = root.at("workers");
  if (!workers.is_sequence() || workers.size() < 1)
    workers.fail("", workers.value_text(), "a list of workers {name, kind: human|robot}");
  for (std::size_t i = 0; i < workers.size(); ++i) {
    const ConfigNode n = workers[i];
    Worker w;
    w.name = n.text("name");
    w.kind = n.choice("kind", "human", {"human", "robot"}) == "human" ? WorkerKind::human
                                                                      : WorkerKind::robot;
    if (m.worker_index(w.name) >= 0)
      n.fail("name", w.name, "a worker name not used before (unique names)");
    m.workers.push_back(w);
  }
  std::vector<std::string> worker_names;
  for (const auto& w : m.workers) worker_names.push_back(w.name);

  const ConfigNode tasks = root.at("tasks");
  if (!tasks.is_sequence() || tasks.size() < 1)
    tasks.fail("", tasks.value_text(), "a list of tasks {name, after, by}");
  // Names first, so `after` may name a task listed further down.
  for (std::size_t i = 0; i < tasks.size(); ++i) {
    Task t;
    t.name = tasks[i].text("name");
    if (m.task_index(t.name) >= 0)
      tasks[i].fail("name", t.name, "a task name not used before (unique names)");
    m.tasks.push_back(t);
  }
  std::vector<std::string> task_names;
  for (const auto& t : m.tasks) task_names.push_back(t.name);

  for (std::size_t i = 0; i < tasks.size(); ++i) {
    const ConfigNode n = tasks[i];
    Task& t = m.tasks[i];
    t.description = n.text("description", "");
    t.zone = n.text("zone", "");
    if (auto a = n.find("after")) {
      if (!a->is_sequence()) a->fail("", a->value_text(), "a list of task names");
      for (std::size_t k = 0; k < a->size(); ++k) {
        const std::string p = (*a)[k].as_text();
        const int pi = m.task_index(p);
        if (pi < 0)
          a->fail(
              "", p,
              fmt::format("names of tasks in this file (task '{}' names an unknown task)", t.name));
        if (static_cast<std::size_t>(pi) == i)
          a->fail("", p, fmt::format("other tasks (task '{}' lists itself)", t.name));
        t.predecessors.push_back(pi);
      }
    }
    t.options.assign(m.workers.size(), std::nullopt);
    const auto by = n.find("by");
    if (!by || !by->is_map() || by->keys().empty())
      n.fail("by", by ? by->value_text() : "missing",
             fmt::format("a map worker -> duration (s) or {{duration, job_quality, ...}}; no "
                         "worker can do task '{}'",
                         t.name));
    for (const std::string& wn : by->keys()) {
      const int w = m.worker_index(wn);
      if (w < 0)
        by->fail(wn, wn,
                 fmt::format("one of the workers ({}) - task '{}' names an unknown worker",
                             fmt::join(worker_names, ", "), t.name));
      const ConfigNode o = by->at(wn);
      TaskOption opt;
      const std::string what = fmt::format("task '{}' on worker '{}'", t.name, wn);
      // Any unreadable or non-finite duration gets the message naming task and worker.
      const std::string allowed = fmt::format("a duration > 0 s, at most {:g} s ({})", kMaxTaskSeconds, what);
      auto read_duration = [&](const ConfigNode& node, std::string_view key) {
        try {
          return key.empty() ? node.as_number() : node.number(key);
        } catch (const ConfigError&) {
          node.fail(key, node.value_text(key), allowed);
        }
      };
      if (o.is_scalar()) {
        opt.duration = read_duration(o, {});
        if (!(opt.duration > 0.0 && opt.duration <= kMaxTaskSeconds))
          by->fail(wn, o.value_text(), allowed);
      } else {
        opt.duration = read_duration(o, "duration");
        if (!(opt.duration > 0.0 && opt.duration <= kMaxTaskSeconds))
          o.fail("duration", o.value_text("duration"), allowed);
        opt.factors.job_quality = factor(o, "job_quality");
        opt.factors.agent_capability = factor(o, "agent_capability");
        opt.factors.economic_cost = factor(o, "economic_cost");
        opt.factors.production_quality = factor(o, "production_quality");
        check_factor(o, "job_quality", opt.factors.job_quality, t.name, wn);
        check_factor(o, "agent_capability", opt.factors.agent_capability, t.name, wn);
        check_factor(o, "economic_cost", opt.factors.economic_cost, t.name, wn);
        check_factor(o, "production_quality", opt.factors.production_quality, t.name, wn);
      }
      t.options[static_cast<std::size_t>(w)] = opt;
    }
  }
  root.check_no_unknown_keys();
  if (const std::string c = find_cycle(m); !c.empty())
    tasks.fail("", c, "precedences without a cycle (these tasks form one)");
  validate_task_model(m);
  return m;
}

}  // namespace

TaskModel load_task_model(const std::filesystem::path& path) {
  return read_task_model(ConfigNode::parse_file(path));
}

TaskModel parse_task_model(const std::string& text, const std::string& name) {
  return read_task_model(ConfigNode::parse_string(text, name));
}

}  // namespace tandem::scheduling
