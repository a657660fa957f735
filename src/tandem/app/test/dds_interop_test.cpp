// ROS 2 wire compatibility against a second DDS vendor: eProsima Fast DDS (tests/fastdds/,
// its own hand-written ROS 2 types) receives what Tandem publishes on rt/joint_states and
// rt/ft_sensor/wrench and decodes the same values; `tandem echo` receives a Fast DDS publisher's
// sensor_msgs/JointState with the same values; `tandem run --dds` reaches a Fast DDS reader.
// All on 127.0.0.1 (the shipped loopback configuration), domains 140..149 (one per test).
// About 2-4 s per test, most of it discovery.
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tandem/app/test/cli_fixture.hpp"
#include "tandem/model/data_paths.hpp"
#include "tandem/runtime/dds_cell_publisher.hpp"

namespace tandem::dds_interop_test {

namespace fs = std::filesystem;
using nlohmann::json;

/// A child process with stdout and stderr in files.
class Child {
 public:
  Child(const std::vector<std::string>& argv, const fs::path& out, const fs::path& err) {
    pid_ = fork();
    if (pid_ == 0) {
      const int o = open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      const int e = open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      dup2(o, 1);
      dup2(e, 2);
      std::vector<char*> args;
      for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
      args.push_back(nullptr);
      execv(args[0], args.data());
      _exit(127);
    }
  }
  ~Child() {
    if (pid_ > 0 && !done_) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
    }
  }
  /// True once the child has exited (the code in code()).
  bool poll() {
    if (done_) return true;
    int status = 0;
    if (waitpid(pid_, &status, WNOHANG) == pid_) {
      done_ = true;
      code_ = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    }
    return done_;
  }
  int wait(double seconds) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    while (!poll() && std::chrono::steady_clock::now() < end)
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    return done_ ? code_ : -2;
  }
  int code() const { return code_; }

 private:
  pid_t pid_ = -1;
  bool done_ = false;
  int code_ = -1;
};

std::vector<json> json_lines(const fs::path& p) {
  std::ifstream in(p);
  std::vector<json> out;
  std::string line;
  while (std::getline(in, line))
    if (!line.empty()) out.push_back(json::parse(line));
  return out;
}

std::string text(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

class DdsInterop : public test::CliFixture {
 protected:
  std::vector<std::string> peer(const std::string& mode, const std::string& what, int domain,
                                int count) const {
    return {TANDEM_FASTDDS_PEER,   mode,        what, "--domain", std::to_string(domain), "--count",
            std::to_string(count), "--timeout", "20"};
  }
};

// State k of the Tandem publisher below: exact values both sides can recompute.
runtime::CellState state(int k) {
  runtime::CellState s;
  s.time = 0.01 * k;
  s.q.resize(6);
  s.qd.resize(6);
  for (int i = 0; i < 6; ++i) {
    s.q[i] = 0.1 * i - 0.003 * k;
    s.qd[i] = 0.25 * i + 1e-3 * k;
  }
  s.ft = {Vec3(1.5 + k, -2.25, 9.81), Vec3(0.125, -0.5 * k, 3e-3)};
  s.ft_valid = true;
  return s;
}
int index_of(const json& header) {
  const double t =
      header["stamp"]["sec"].get<double>() + 1e-9 * header["stamp"]["nanosec"].get<double>();
  return static_cast<int>(std::lround(t / 0.01));
}

TEST_F(DdsInterop, FastDdsDecodesTandemsJointStatesAndWrenches) {
  runtime::DdsParams dp;
  dp.domain_id = 140;
  dp.config = runtime::loopback_config();
  const runtime::DdsParticipant participant(dp);
  runtime::CellStatePublisherParams pp;
  pp.joint_names = {"shoulder_pan", "shoulder_lift", "elbow", "wrist_1", "wrist_2", "wrist_3"};
  pp.sensor_frame = "ft_sensor";
  runtime::CellStatePublisher pub(participant, pp);
  Child joints(peer("sub", "joint_states", 140, 5), dir_ / "joints.out", dir_ / "joints.err");
  Child wrench(peer("sub", "wrench", 140, 5), dir_ / "wrench.out", dir_ / "wrench.err");
  // Best effort: publish at 100 Hz until both readers have had their samples.
  int k = 0;
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (!(joints.poll() && wrench.poll()) && std::chrono::steady_clock::now() < end) {
    pub.push(state(k++));
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ASSERT_EQ(joints.wait(1), 0) << text(dir_ / "joints.err");
  ASSERT_EQ(wrench.wait(1), 0) << text(dir_ / "wrench.err");

  const auto js = json_lines(dir_ / "joints.out");
  ASSERT_EQ(js.size(), 5u);
  for (const json& m : js) {
    const int n = index_of(m["header"]);
    const runtime::CellState sent = state(n);
    EXPECT_EQ(m["name"], json(pp.joint_names));
    EXPECT_EQ(m["header"]["frame_id"], "");
    ASSERT_EQ(m["position"].size(), 6u);
    ASSERT_EQ(m["velocity"].size(), 6u);
    EXPECT_TRUE(m["effort"].empty());
    for (int i = 0; i < 6; ++i) {
      EXPECT_EQ(m["position"][i].get<double>(), sent.q[i]) << "sample " << n << " joint " << i;
      EXPECT_EQ(m["velocity"][i].get<double>(), sent.qd[i]) << "sample " << n << " joint " << i;
    }
  }
  const auto ws = json_lines(dir_ / "wrench.out");
  ASSERT_EQ(ws.size(), 5u);
  for (const json& m : ws) {
    const int n = index_of(m["header"]);
    const runtime::CellState sent = state(n);
    EXPECT_EQ(m["header"]["frame_id"], "ft_sensor");
    for (int i = 0; i < 3; ++i) {
      EXPECT_EQ(m["force"][i].get<double>(), sent.ft.force[i]) << "sample " << n;
      EXPECT_EQ(m["torque"][i].get<double>(), sent.ft.torque[i]) << "sample " << n;
    }
  }
}

TEST_F(DdsInterop, TandemEchoPrintsAFastDdsPublishersJointStates) {
  Child echo({TANDEM_BINARY, "echo", "/joint_states", "--domain", "141", "--count", "5",
              "--timeout", "20"},
             dir_ / "echo.out", dir_ / "echo.err");
  Child pub(peer("pub", "joint_states", 141, 30), dir_ / "pub.out", dir_ / "pub.err");
  ASSERT_EQ(echo.wait(25), 0) << text(dir_ / "echo.err");
  // The peer is ended with the test (it would wait for acknowledgements from the gone reader).
  const auto lines = json_lines(dir_ / "echo.out");
  ASSERT_EQ(lines.size(), 5u);
  int last = -1;
  for (const json& m : lines) {
    // The peer's sample k (tests/fastdds/fastdds_peer.cpp, joint_state_sample).
    const int k = m["header"]["stamp"]["sec"].get<int>();
    EXPECT_GT(k, last);  // in order, reliable
    last = k;
    EXPECT_EQ(m["header"]["stamp"]["nanosec"].get<int>(), 1000 * k);
    EXPECT_EQ(m["header"]["frame_id"], "fastdds");
    ASSERT_EQ(m["name"].size(), 6u);
    for (int i = 0; i < 6; ++i) {
      EXPECT_EQ(m["name"][i], "joint_" + std::to_string(i + 1));
      EXPECT_EQ(m["position"][i].get<double>(), 0.1 * i + 0.001 * k);
      EXPECT_EQ(m["velocity"][i].get<double>(), -0.5 * i);
      EXPECT_EQ(m["effort"][i].get<double>(), 1.5 * i + 0.25 * k);
    }
  }
}

TEST_F(DdsInterop, TandemRunDdsReachesAFastDdsReader) {
  Child joints(peer("sub", "joint_states", 142, 20), dir_ / "joints.out", dir_ / "joints.err");
  const auto r =
      test::run_tandem("run '" + (model::data_dir() / "scenarios" / "demo.yaml").string() +
                           "' --duration 4 --json --out runs --dds --dds-domain 142"
                           " --dds-wait-readers 1",
                       dir_);
  ASSERT_EQ(r.code, 0) << r.err;
  ASSERT_EQ(joints.wait(20), 0) << text(dir_ / "joints.err");
  const json summary = json::parse(r.out);
  // 4 s of cell time at 100 Hz: 400 states pushed, each published or dropped (a queue of 256:
  // drops only if the publisher thread starves for a long while on a loaded machine).
  EXPECT_EQ(summary["dds"]["states_pushed"], 400);
  EXPECT_EQ(
      summary["dds"]["states_published"].get<int>() + summary["dds"]["states_dropped"].get<int>(),
      400);
  EXPECT_EQ(summary["dds"]["write_errors"], 0);
  const auto js = json_lines(dir_ / "joints.out");
  ASSERT_EQ(js.size(), 20u);
  double last = -1.0;
  for (const json& m : js) {
    EXPECT_EQ(m["name"].size(), 6u);  // the UR5's joints
    EXPECT_EQ(m["position"].size(), 6u);
    const double t = m["header"]["stamp"]["sec"].get<double>() +
                     1e-9 * m["header"]["stamp"]["nanosec"].get<double>();
    EXPECT_GT(t, last);  // cell time, increasing
    EXPECT_LE(t, 4.0);
    last = t;
  }
}

TEST_F(DdsInterop, TandemTopicsListsWhatIsPublishedWithItsRos2Type) {
  runtime::DdsParams dp;
  dp.domain_id = 143;
  dp.config = runtime::loopback_config();
  const runtime::DdsParticipant participant(dp);
  runtime::CellStatePublisherParams pp;
  pp.joint_names = {"a", "b"};
  runtime::CellStatePublisher pub(participant, pp);
  const auto r = test::run_tandem("topics --domain 143 --wait 1.5 --json", dir_);
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = json::parse(r.out);
  std::map<std::string, json> by_name;
  for (const json& t : j["topics"]) by_name[t["topic"].get<std::string>()] = t;
  ASSERT_EQ(by_name.count("rt/joint_states"), 1u) << r.out;
  EXPECT_EQ(by_name["rt/joint_states"]["types"], json({"sensor_msgs::msg::dds_::JointState_"}));
  EXPECT_EQ(by_name["rt/joint_states"]["writers"], 1);
  EXPECT_EQ(by_name["rt/joint_states"]["readers"], 0);
  EXPECT_EQ(by_name["rt/joint_states"]["ros_name"], "/joint_states");
  EXPECT_EQ(by_name["rt/clock"]["types"], json({"rosgraph_msgs::msg::dds_::Clock_"}));
  EXPECT_EQ(by_name["rt/ft_sensor/wrench"]["types"],
            json({"geometry_msgs::msg::dds_::WrenchStamped_"}));
  EXPECT_EQ(by_name.count("DCPSPublication"), 0u);  // the asking process's own discovery readers
}

}  // namespace tandem::dds_interop_test
