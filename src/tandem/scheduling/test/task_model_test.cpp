// Task model loader: shipped files load; every kind of bad model fails with a message naming
// the tasks concerned.
#include "tandem/scheduling/task_model.hpp"

#include <gtest/gtest.h>

namespace tandem::scheduling {
namespace {

const std::string kHeader = R"(name: t
workers:
  - {name: operator, kind: human}
  - {name: robot, kind: robot}
)";

std::string error_of(const std::string& tasks_yaml) {
  try {
    parse_task_model(kHeader + tasks_yaml, "bad.yaml");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(TaskModel, ShippedModelsLoadAndAreConsistent) {
  for (const char* f : {"elevator-panel", "counterweight-line", "material-loading"}) {
    const TaskModel m =
        load_task_model(std::string(TANDEM_DATA_DIR) + "/scenarios/tasks/" + f + ".yaml");
    EXPECT_GE(m.task_count(), 8) << f;
    EXPECT_GE(m.worker_count(), 2) << f;
    for (int i = 0; i < m.task_count(); ++i)
      for (int w = 0; w < m.worker_count(); ++w)
        if (m.can_do(i, w)) {
          EXPECT_GT(m.duration(i, w), 0.0);
          EXPECT_GE(m.cost(i, w), 0.0);
        }
  }
  const TaskModel p =
      load_task_model(std::string(TANDEM_DATA_DIR) + "/scenarios/tasks/elevator-panel.yaml");
  EXPECT_GE(p.task_count(), 25);
  EXPECT_EQ(p.worker_count(), 2);
}

TEST(TaskModel, CostIsTheWeightedSumOfTheFactors) {
  const TaskModel m = parse_task_model(
      kHeader +
          R"(weights: {job_quality: 2, agent_capability: 3, economic_cost: 5, production_quality: 7}
tasks:
  - name: a
    by:
      operator: {duration: 4, job_quality: 0.5, agent_capability: 0.25, economic_cost: 0.1, production_quality: 1}
      robot: 6
)",
      "ok.yaml");
  EXPECT_DOUBLE_EQ(m.cost(0, 0), 2 * 0.5 + 3 * 0.25 + 5 * 0.1 + 7 * 1.0);
  EXPECT_DOUBLE_EQ(m.cost(0, 1), 0.0);
  EXPECT_DOUBLE_EQ(m.duration(0, 1), 6.0);
}

TEST(TaskModel, PrecedenceCycleNamesTheTasks) {
  const std::string e = error_of(R"(tasks:
  - {name: a, after: [c], by: {operator: 1}}
  - {name: b, after: [a], by: {operator: 1}}
  - {name: c, after: [b], by: {robot: 1}}
  - {name: d, by: {robot: 1}}
)");
  EXPECT_NE(e.find("cycle"), std::string::npos) << e;
  for (const char* t : {"'a'", "'b'", "'c'"}) EXPECT_NE(e.find(t), std::string::npos) << e;
  EXPECT_EQ(e.find("'d'"), std::string::npos) << e;
  EXPECT_NE(e.find("bad.yaml"), std::string::npos) << e;
}

TEST(TaskModel, TaskNobodyCanDoIsNamed) {
  const std::string e = error_of(R"(tasks:
  - {name: a, by: {operator: 1}}
  - {name: weld_seam, by: {}}
)");
  EXPECT_NE(e.find("weld_seam"), std::string::npos) << e;
  EXPECT_NE(e.find("no worker"), std::string::npos) << e;
}

TEST(TaskModel, NonPositiveDurationIsNamed) {
  for (const char* d : {"0", "-3", "{duration: 0}", ".nan"}) {
    const std::string e = error_of(std::string(R"(tasks:
  - {name: a, by: {operator: 1}}
  - {name: tighten, by: {robot: )") +
                                   d + "}}\n");
    EXPECT_NE(e.find("tighten"), std::string::npos) << d << ": " << e;
    EXPECT_NE(e.find("> 0"), std::string::npos) << d << ": " << e;
  }
}

TEST(TaskModel, UnknownWorkerAndUnknownPredecessorAreNamed) {
  std::string e = error_of(R"(tasks:
  - {name: a, by: {operator: 1, robto: 2}}
)");
  EXPECT_NE(e.find("robto"), std::string::npos) << e;
  EXPECT_NE(e.find("task 'a'"), std::string::npos) << e;
  EXPECT_NE(e.find("operator, robot"), std::string::npos) << e;
  e = error_of(R"(tasks:
  - {name: a, after: [nope], by: {operator: 1}}
)");
  EXPECT_NE(e.find("nope"), std::string::npos) << e;
  EXPECT_NE(e.find("task 'a'"), std::string::npos) << e;
}

TEST(TaskModel, TyposAndBadFactorsFail) {
  EXPECT_NE(error_of(R"(tasks:
  - {name: a, by: {operator: 1}, aftr: []}
)")
                .find("aftr"),
            std::string::npos);
  EXPECT_NE(error_of(R"(tasks:
  - {name: a, by: {operator: {duration: 1, job_quality: 1.5}}}
)")
                .find("[0, 1]"),
            std::string::npos);
  EXPECT_NE(error_of(R"(tasks:
  - {name: a, by: {operator: 1}}
  - {name: a, by: {robot: 1}}
)")
                .find("unique"),
            std::string::npos);
}

TEST(TaskModel, ValidateCatchesModelsBuiltInCode) {
  TaskModel m;
  m.name = "code";
  m.workers = {{"h", WorkerKind::human}};
  Task a;
  a.name = "a";
  a.options = {TaskOption{1.0, {}}};
  Task b = a;
  b.name = "b";
  a.predecessors = {1};
  b.predecessors = {0};
  m.tasks = {a, b};
  try {
    validate_task_model(m);
    FAIL() << "cycle not detected";
  } catch (const ConfigError& e) {
    const std::string msg = e.what();
    EXPECT_TRUE(msg.find("'a' -> 'b' -> 'a'") != std::string::npos ||
                msg.find("'b' -> 'a' -> 'b'") != std::string::npos)
        << msg;
  }
  m.tasks[1].predecessors.clear();
  EXPECT_NO_THROW(validate_task_model(m));
  const auto reach = m.transitive_predecessors();
  EXPECT_TRUE(reach[0][1]);
  EXPECT_FALSE(reach[1][0]);
  m.tasks[1].options[0]->duration = -1.0;
  EXPECT_THROW(validate_task_model(m), ConfigError);
}

}  // namespace
}  // namespace tandem::scheduling
