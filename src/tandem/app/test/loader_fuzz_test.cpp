// Mutation fuzzing of every file loader (issue 15): the shipped files (scenarios of each type,
// robots, tools, the human model, task models) and files written by the project's own writers
// (taught path, psi log, identification log, reaching dataset and its dataset.json, S-ANN model,
// URDF) are mutated by a seeded TextMutator and loaded. Every input must either load or be
// rejected with a ConfigError whose one-line message names the file; nothing else may escape, and
// no input may take longer than kMaxSecondsPerInput of CPU time.
//
// Inputs per loader: TANDEM_FUZZ_ITERATIONS (default kDefaultIterations, sized for CI: about
// 50 s of CPU for all 18 loaders in the Release build); TANDEM_FUZZ_SEED changes the sequence.
// Each test prints one line of figures: inputs, accepted, rejected, rejections that name a line,
// the slowest input (CPU time, which the limit applies to, and wall time). An input that fails is
// kept in the build folder (fuzz-failures/<loader>-<index>-<file>) so it can be replayed.
#include <time.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <console_bridge/console.h>
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "tandem/app/csv_log.hpp"
#include "tandem/app/prediction_commands.hpp"
#include "tandem/app/scenario.hpp"
#include "tandem/app/test/text_mutator.hpp"
#include "tandem/app/threshold_tuning.hpp"
#include "tandem/core/config.hpp"
#include "tandem/core/so3.hpp"
#include "tandem/interaction/tool_identification.hpp"
#include "tandem/model/data_paths.hpp"
#include "tandem/model/human_body.hpp"
#include "tandem/model/robot_description.hpp"
#include "tandem/model/tool_description.hpp"
#include "tandem/motion/taught_path.hpp"
#include "tandem/prediction/mlp.hpp"
#include "tandem/prediction/sann.hpp"
#include "tandem/scheduling/task_model.hpp"

namespace tandem::loader_fuzz {

namespace fs = std::filesystem;

/// CI size (the whole of .ci/run must stay under 20 min here); long runs set TANDEM_FUZZ_ITERATIONS.
constexpr long kDefaultIterations = 1000;
/// The limit on one input, s of CPU time (a loader reads a file of a few kB to a few MB).
constexpr double kMaxSecondsPerInput = 1.0;

long iterations() {
  const char* e = std::getenv("TANDEM_FUZZ_ITERATIONS");
  if (e == nullptr || *e == '\0') return kDefaultIterations;
  const long n = std::strtol(e, nullptr, 10);
  return n > 0 ? n : kDefaultIterations;
}

std::uint64_t base_seed() {
  const char* e = std::getenv("TANDEM_FUZZ_SEED");
  return e == nullptr || *e == '\0' ? 1u : std::strtoull(e, nullptr, 10);
}

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void write_text(const fs::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out << text;
}

/// One file of a loader's input that the fuzzer mutates (the others stay as they are).
struct SeedFile {
  std::string name;  ///< file name inside the work folder
  std::string text;
};

/// A loader under test: the files it reads (written unmutated into the work folder before the
/// run) and the call that loads the input, given the work folder and the mutated file's path.
struct LoaderSpec {
  std::string name;
  std::vector<SeedFile> seeds;
  std::function<void(const fs::path& dir, const fs::path& file)> load;
  /// Files written once into the work folder before the run (e.g. a dataset's other files).
  std::vector<SeedFile> companions;
  /// Set up the work folder further (e.g. links to shipped files next to the input).
  std::function<void(const fs::path& dir)> prepare;
};

struct FuzzFigures {
  long inputs = 0, accepted = 0, rejected = 0, rejected_with_line = 0, failures = 0;
  double max_seconds = 0.0;      ///< CPU time of the slowest input (the limit applies to this)
  double max_wall_seconds = 0.0; ///< wall time of the slowest input by the wall clock
  long slowest = -1;
};

/// CPU time of this thread, s: what an input costs, whatever else the machine is doing (on the
/// shared build machine, at load 8 on 2 cores, wall times of the same input vary 4-fold).
double thread_cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

/// "file:12: ..." names a line; a file-level problem (e.g. a truncated header) may not.
bool names_a_line(const std::string& msg, const std::string& dir) {
  const std::size_t at = msg.find(dir);
  if (at == std::string::npos) return false;
  const std::size_t colon = msg.find(':', at + dir.size());
  return colon != std::string::npos && colon + 1 < msg.size() &&
         std::isdigit(static_cast<unsigned char>(msg[colon + 1]));
}

FuzzFigures run_fuzz(const LoaderSpec& spec) {
  const fs::path dir = fs::temp_directory_path() /
                       fmt::format("tandem_fuzz_{}_{}", spec.name, static_cast<long>(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  for (const auto& c : spec.companions) write_text(dir / c.name, c.text);
  for (const auto& s : spec.seeds) write_text(dir / s.name, s.text);
  if (spec.prepare) spec.prepare(dir);
  const fs::path failures = fs::current_path() / "fuzz-failures";

  // The unmutated seeds must load: otherwise every mutation is rejected for the wrong reason.
  for (const auto& s : spec.seeds) {
    try {
      spec.load(dir, dir / s.name);
    } catch (const std::exception& e) {
      ADD_FAILURE() << spec.name << ": the unmutated seed " << s.name << " does not load: " << e.what();
      return {};
    }
  }

  // Crash-free is checked by reaching the end; a sanitizer build aborts at the first report.
  std::uint64_t seed = base_seed();
  for (const char c : spec.name) seed = seed * 131 + static_cast<unsigned char>(c);
  test::TextMutator mutator(seed);
  std::mt19937_64 choose(seed ^ 0x9e3779b97f4a7c15ull);
  FuzzFigures f;
  const long n = iterations();
  const std::string dir_text = dir.string();
  for (long i = 0; i < n; ++i) {
    const SeedFile& s = spec.seeds[std::uniform_int_distribution<std::size_t>(0, spec.seeds.size() - 1)(choose)];
    const std::string input = mutator.mutate(s.text);
    const fs::path file = dir / s.name;
    write_text(file, input);
    std::string problem;
    const double c0 = thread_cpu_seconds();
    const auto t0 = std::chrono::steady_clock::now();
    try {
      spec.load(dir, file);
      ++f.accepted;
    } catch (const ConfigError& e) {
      ++f.rejected;
      const std::string msg = e.what();
      if (msg.find(dir_text) == std::string::npos)
        problem = "the message does not name the file: " + msg;
      else if (msg.find('\n') != std::string::npos)
        problem = "the message is not one line: " + msg;
      if (names_a_line(msg, dir_text)) ++f.rejected_with_line;
    } catch (const std::exception& e) {
      problem = std::string("not a ConfigError: ") + e.what();
    }
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const double dt = thread_cpu_seconds() - c0;
    f.max_wall_seconds = std::max(f.max_wall_seconds, wall);
    if (dt > f.max_seconds) {
      f.max_seconds = dt;
      f.slowest = i;
    }
    if (dt > kMaxSecondsPerInput) problem += fmt::format(" (took {:.3f} s CPU, {:.3f} s wall)", dt, wall);
    if (!problem.empty()) {
      ++f.failures;
      if (f.failures <= 5) {
        fs::create_directories(failures);
        const fs::path keep = failures / fmt::format("{}-{}-{}", spec.name, i, s.name);
        write_text(keep, input);
        ADD_FAILURE() << spec.name << " input " << i << " (" << keep.string() << "): " << problem;
      }
    }
    write_text(file, s.text);  // the next input starts from the seeds again
    ++f.inputs;
    if (f.inputs % 10000 == 0 && f.inputs < n) {  // long runs: figures so far, if cut short
      std::printf("[fuzz] %-28s %ld inputs so far: accepted %ld rejected %ld failures %ld slowest %.4f s CPU, %.4f s wall\n",
                  spec.name.c_str(), f.inputs, f.accepted, f.rejected, f.failures, f.max_seconds, f.max_wall_seconds);
      std::fflush(stdout);
    }
  }
  fs::remove_all(dir);
  std::printf(
      "[fuzz] %-28s inputs %ld  accepted %ld  rejected %ld (%ld name a line)  not-ConfigError, "
      "unclear or slow %ld  slowest input %.4f s CPU (#%ld), slowest wall %.4f s\n",
      spec.name.c_str(), f.inputs, f.accepted, f.rejected, f.rejected_with_line, f.failures,
      f.max_seconds, f.slowest, f.max_wall_seconds);
  return f;
}

void expect_clean(const FuzzFigures& f) {
  EXPECT_EQ(f.inputs, iterations());
  EXPECT_EQ(f.failures, 0);
  EXPECT_LE(f.max_seconds, kMaxSecondsPerInput);
  // Both outcomes must occur, or the mutations are not exercising the loader.
  EXPECT_GT(f.accepted, 0);
  EXPECT_GT(f.rejected, 0);
}

// ------------------------------------------------------------------------------ seed files

std::vector<SeedFile> shipped(const fs::path& folder, const std::string& type = {}) {
  std::vector<SeedFile> out;
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(folder))
    if (e.path().extension() == ".yaml") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  for (const auto& p : files) {
    if (!type.empty()) {
      const YAML::Node n = YAML::LoadFile(p.string());
      const std::string t = n["type"] ? n["type"].as<std::string>() : "cartesian_tracking";
      if (t != type) continue;
    }
    out.push_back({p.filename().string(), read_text(p)});
  }
  return out;
}

LoaderSpec scenario_spec(const std::string& type) {
  LoaderSpec s;
  s.name = "scenario_" + type;
  s.seeds = shipped(model::data_dir() / "scenarios", type);
  // Task models and a cell's phase scenarios are named relative to the scenario's folder.
  s.prepare = [](const fs::path& dir) {
    fs::create_directory_symlink(model::data_dir() / "scenarios" / "tasks", dir / "tasks");
    fs::create_directory_symlink(model::data_dir() / "scenarios" / "cell-assembly", dir / "cell-assembly");
  };
  s.load = [](const fs::path&, const fs::path& file) { (void)app::load_scenario(file); };
  return s;
}

/// A URDF of a shipped robot description (the project has no URDF writer; this is the import's
/// own format, so the seed exercises every element the import reads).
std::string urdf_of(const model::RobotDescription& r) {
  auto origin = [](const Pose& X) {
    const Vec3 rpy = rpy_from_rotation(X.rotation());
    return fmt::format("<origin xyz=\"{:.9g} {:.9g} {:.9g}\" rpy=\"{:.9g} {:.9g} {:.9g}\"/>",
                       X.position.x(), X.position.y(), X.position.z(), rpy.x(), rpy.y(), rpy.z());
  };
  std::string u = fmt::format("<?xml version=\"1.0\"?>\n<robot name=\"{}\">\n  <link name=\"base\"/>\n", r.name);
  std::string parent = "base";
  for (std::size_t i = 0; i < r.joints.size(); ++i) {
    const auto& j = r.joints[i];
    const std::string link = fmt::format("link{}", i + 1);
    u += fmt::format(
        "  <joint name=\"{}\" type=\"{}\">\n    <parent link=\"{}\"/><child link=\"{}\"/>\n    {}\n"
        "    <axis xyz=\"{:.9g} {:.9g} {:.9g}\"/>\n"
        "    <limit lower=\"{:.9g}\" upper=\"{:.9g}\" velocity=\"{:.9g}\" effort=\"{:.9g}\"/>\n"
        "    <dynamics damping=\"{:.9g}\"/>\n  </joint>\n",
        j.name, j.type == model::JointType::prismatic ? "prismatic" : "revolute", parent, link,
        origin(j.origin), j.axis.x(), j.axis.y(), j.axis.z(), j.limits.lower, j.limits.upper,
        j.limits.velocity, j.limits.effort, j.damping);
    const Mat3& I = j.link.inertia;
    u += fmt::format(
        "  <link name=\"{}\">\n    <inertial><origin xyz=\"{:.9g} {:.9g} {:.9g}\"/><mass value=\"{:.9g}\"/>\n"
        "      <inertia ixx=\"{:.9g}\" ixy=\"{:.9g}\" ixz=\"{:.9g}\" iyy=\"{:.9g}\" iyz=\"{:.9g}\" "
        "izz=\"{:.9g}\"/></inertial>\n",
        link, j.link.com.x(), j.link.com.y(), j.link.com.z(), j.link.mass, I(0, 0), I(0, 1),
        I(0, 2), I(1, 1), I(1, 2), I(2, 2));
    if (j.capsule)
      u += fmt::format(
          "    <collision><geometry><cylinder radius=\"{:.9g}\" length=\"{:.9g}\"/></geometry>"
          "</collision>\n",
          j.capsule->radius, (j.capsule->b - j.capsule->a).norm());
    u += "  </link>\n";
    parent = link;
  }
  u += fmt::format(
      "  <joint name=\"to_flange\" type=\"fixed\">\n    <parent link=\"{}\"/><child link=\"flange\"/>\n"
      "    {}\n  </joint>\n  <link name=\"flange\"/>\n</robot>\n",
      parent, origin(r.flange));
  return u;
}

/// urdfdom's console output off for a scope: it reports every parse problem on stderr as well
/// as in its result, and 100 000 inputs would flood the test log. Only urdfdom's channel is
/// silenced (not stderr), so a sanitizer report still shows.
class QuietUrdfdom {
 public:
  QuietUrdfdom() : saved_(console_bridge::getLogLevel()) {
    console_bridge::setLogLevel(console_bridge::CONSOLE_BRIDGE_LOG_NONE);
  }
  ~QuietUrdfdom() { console_bridge::setLogLevel(saved_); }
  QuietUrdfdom(const QuietUrdfdom&) = delete;
  QuietUrdfdom& operator=(const QuietUrdfdom&) = delete;

 private:
  console_bridge::LogLevel saved_;
};

/// A written seed folder (the project's writers), shared by the tests of one process.
const fs::path& seed_dir() {
  static const fs::path dir = [] {
    const fs::path d =
        fs::temp_directory_path() / fmt::format("tandem_fuzz_seeds_{}", static_cast<long>(getpid()));
    fs::remove_all(d);
    fs::create_directories(d);
    return d;
  }();
  return dir;
}

std::string taught_path_seed() {
  const model::RobotDescription ur5 = model::load_robot(model::find_robot_file("ur5"));
  motion::TaughtPath path(ur5.dof());
  for (int k = 0; k < 40; ++k) {
    motion::PathSample s;
    s.t = 0.004 * k;
    s.pose.position = Vec3(0.4 + 0.001 * k, 0.1 * std::sin(0.1 * k), 0.3);
    s.pose.orientation = Quat(Eigen::AngleAxisd(0.01 * k, Vec3::UnitZ()));
    s.q = ur5.home;
    s.q[0] += 0.002 * k;
    s.tool_on = k >= 10 && k < 30;
    EXPECT_EQ(path.append(s), Status::ok);
  }
  const fs::path f = seed_dir() / "taught.csv";
  path.save(f);
  return read_text(f);
}

std::string psi_log_seed() {
  app::SignalLog log({"t", "psi"}, 300);
  std::mt19937_64 rng(7);
  std::lognormal_distribution<double> psi(-6.0, 0.5);
  for (int k = 0; k < 300; ++k) {
    log.new_row();
    log.set(0, 0.001 * k);
    log.set(1, psi(rng));
  }
  const fs::path f = seed_dir() / "psi.csv";
  log.write_csv(f);
  return read_text(f);
}

std::string identification_log_seed() {
  std::vector<interaction::ToolIdentificationSample> samples;
  std::mt19937_64 rng(11);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int k = 0; k < 200; ++k) {
    interaction::ToolIdentificationSample s;
    s.reading_S.force = Vec3(n(rng), n(rng), n(rng) - 20.0);
    s.reading_S.torque = Vec3(n(rng), n(rng), n(rng)) * 0.1;
    s.motion.acceleration = Vec3(n(rng), n(rng), n(rng));
    s.motion.angular_acceleration = Vec3(n(rng), n(rng), n(rng));
    s.motion.angular_velocity = Vec3(n(rng), n(rng), n(rng));
    s.motion.gravity = Vec3(0, 0, -9.81);
    samples.push_back(s);
  }
  const fs::path f = seed_dir() / "identification.csv";
  interaction::write_identification_log(f, samples);
  return read_text(f);
}

/// people.csv, movements.csv, frames.csv and dataset.json of a small simulated dataset.
std::map<std::string, std::string> reaching_seed() {
  app::ReachingDataOptions o;
  o.out = seed_dir() / "reaching";
  o.seed = 5;
  o.people = 2;
  o.movements = 3;
  app::make_reaching_data(o);
  std::map<std::string, std::string> files;
  for (const char* n : {"dataset.json", "people.csv", "movements.csv", "frames.csv"})
    files[n] = read_text(o.out / n);
  return files;
}

std::string sann_seed() {
  prediction::SannModel m;
  m.mlp = prediction::Mlp({3 * m.past_points, 8, 3 * m.future_points}, 3);
  return prediction::sann_to_text(m);
}

// ----------------------------------------------------------------------------------- tests

TEST(LoaderFuzz, ScenarioCartesianTracking) { expect_clean(run_fuzz(scenario_spec("cartesian_tracking"))); }
TEST(LoaderFuzz, ScenarioWalkthrough) { expect_clean(run_fuzz(scenario_spec("walkthrough"))); }
TEST(LoaderFuzz, ScenarioToolExcitation) { expect_clean(run_fuzz(scenario_spec("tool_excitation"))); }
TEST(LoaderFuzz, ScenarioGuiding) { expect_clean(run_fuzz(scenario_spec("guiding"))); }
TEST(LoaderFuzz, ScenarioScheduling) { expect_clean(run_fuzz(scenario_spec("scheduling"))); }
TEST(LoaderFuzz, ScenarioCoaching) { expect_clean(run_fuzz(scenario_spec("coaching"))); }
TEST(LoaderFuzz, ScenarioSafety) { expect_clean(run_fuzz(scenario_spec("safety"))); }
TEST(LoaderFuzz, ScenarioPredictionLoop) { expect_clean(run_fuzz(scenario_spec("prediction_loop"))); }
TEST(LoaderFuzz, ScenarioCellAssembly) { expect_clean(run_fuzz(scenario_spec("cell_assembly"))); }

TEST(LoaderFuzz, RobotDescriptions) {
  LoaderSpec s;
  s.name = "robot_description";
  s.seeds = shipped(model::data_dir() / "models" / "robots");
  s.load = [](const fs::path&, const fs::path& f) { (void)model::load_robot(f); };
  expect_clean(run_fuzz(s));
}

TEST(LoaderFuzz, ToolDescriptions) {
  LoaderSpec s;
  s.name = "tool_description";
  s.seeds = shipped(model::data_dir() / "models" / "tools");
  s.load = [](const fs::path&, const fs::path& f) { (void)model::load_tool(f); };
  expect_clean(run_fuzz(s));
}

TEST(LoaderFuzz, HumanModel) {
  LoaderSpec s;
  s.name = "human_model";
  s.seeds = shipped(model::data_dir() / "models" / "humans");
  s.load = [](const fs::path&, const fs::path& f) { (void)model::load_human(f); };
  expect_clean(run_fuzz(s));
}

TEST(LoaderFuzz, UrdfImport) {
  LoaderSpec s;
  s.name = "urdf_import";
  for (const char* robot : {"ur5", "kuka_lwr4"})
    s.seeds.push_back({std::string(robot) + ".urdf",
                       urdf_of(model::load_robot(model::find_robot_file(robot)))});
  s.load = [](const fs::path&, const fs::path& f) { (void)model::load_robot(f); };
  const QuietUrdfdom quiet;
  expect_clean(run_fuzz(s));
}

TEST(LoaderFuzz, TaskModels) {
  LoaderSpec s;
  s.name = "task_model";
  s.seeds = shipped(model::data_dir() / "scenarios" / "tasks");
  s.load = [](const fs::path&, const fs::path& f) { (void)scheduling::load_task_model(f); };
  expect_clean(run_fuzz(s));
}

TEST(LoaderFuzz, TaughtPathCsv) {
  LoaderSpec s;
  s.name = "taught_path";
  s.seeds = {{"taught.csv", taught_path_seed()}};
  s.load = [](const fs::path&, const fs::path& f) { (void)motion::TaughtPath::load(f); };
  expect_clean(run_fuzz(s));
}

TEST(LoaderFuzz, PsiLog) {
  LoaderSpec s;
  s.name = "psi_log";
  s.seeds = {{"psi.csv", psi_log_seed()}};
  s.load = [](const fs::path&, const fs::path& f) { (void)app::read_psi_log(f, 0.001, 0.0); };
  expect_clean(run_fuzz(s));
}

TEST(LoaderFuzz, IdentificationLog) {
  LoaderSpec s;
  s.name = "identification_log";
  s.seeds = {{"identification.csv", identification_log_seed()}};
  s.load = [](const fs::path&, const fs::path& f) { (void)interaction::read_identification_log(f); };
  expect_clean(run_fuzz(s));
}

TEST(LoaderFuzz, ReachingDatasetCsv) {
  const auto files = reaching_seed();
  LoaderSpec s;
  s.name = "reaching_dataset";
  for (const auto& [name, text] : files)
    (name == "dataset.json" ? s.companions : s.seeds).push_back({name, text});
  s.load = [](const fs::path& dir, const fs::path&) { (void)app::load_reaching_data(dir); };
  expect_clean(run_fuzz(s));
}

TEST(LoaderFuzz, ReachingDatasetJson) {
  const auto files = reaching_seed();
  LoaderSpec s;
  s.name = "reaching_dataset_json";
  for (const auto& [name, text] : files)
    (name == "dataset.json" ? s.seeds : s.companions).push_back({name, text});
  s.load = [](const fs::path& dir, const fs::path&) { (void)app::load_reaching_data(dir); };
  expect_clean(run_fuzz(s));
}

TEST(LoaderFuzz, SannModel) {
  LoaderSpec s;
  s.name = "sann_model";
  s.seeds = {{"predictor.sann", sann_seed()}};
  s.load = [](const fs::path&, const fs::path& f) { (void)app::load_predictor(f); };
  expect_clean(run_fuzz(s));
}

}  // namespace tandem::loader_fuzz
