// `tandem fake-controller rsi` and `tandem rsi-check` end to end on 127.0.0.1: the exit-code
// contract (2 bad input, 1 a driver fault at run time with one line naming it, 0 ok). ~3 s.
#include <unistd.h>

#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tandem/app/test/cli_fixture.hpp"

// A named namespace: the unity build puts this file beside the other CLI tests.
namespace tandem::rsi_cli_test {

class RsiCli : public test::CliFixture {
 protected:
  // rsi-check binds port 0 (any free one: tests of other checkouts run at the same time) and
  // prints it on stderr; this shell waits for it and leaves it in $port (empty after ~5 s).
  // run_tandem's `cd dir &&` goes to the background with rsi-check: hence `cd` again.
  std::string check_then_port(const std::string& check_args) const {
    return "rsi-check --robot 127.0.0.1:0 " + check_args + " 2>check.err & c=$!; cd '" +
           dir_.string() + "'; " +
           R"(port=; for i in $(seq 250); do )"
           R"(port=$(sed -n 's/.* on UDP [0-9.]*:\([0-9][0-9]*\) .*/\1/p' check.err 2>/dev/null); )"
           R"([ -n "$port" ] && break; sleep 0.02; done; )";
  }
  std::string check_err() const {
    std::ifstream in(dir_ / "check.err");
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  }
  /// The fake controller's JSON: it runs in the background and ends just after rsi-check.
  nlohmann::json fake_counters() const {
    for (int attempt = 0; attempt < 100; ++attempt) {
      std::ifstream in(dir_ / "fc.json");
      std::stringstream ss;
      ss << in.rdbuf();
      const auto j = nlohmann::json::parse(ss.str(), nullptr, false);
      if (!j.is_discarded()) return j;
      ::usleep(50'000);
    }
    ADD_FAILURE() << "the fake controller wrote no counters";
    return nlohmann::json::object();
  }
  /// rsi-check, then the fake controller in the background sending to its port; the result
  /// is rsi-check's (exit code, stdout, stderr).
  test::CliResult link(const std::string& fake_args, const std::string& check_args) const {
    auto r = test::run_tandem(check_then_port(check_args) + "'" + std::string(TANDEM_BINARY) +
                                  "' fake-controller rsi " + fake_args +
                                  " --port \"$port\" --json >fc.json 2>fc.err & wait $c",
                              dir_);
    r.err = check_err();
    return r;
  }
};

TEST_F(RsiCli, BothCommandsHaveHelp) {
  for (const char* cmd :
       {"fake-controller --help", "fake-controller rsi --help", "rsi-check --help"}) {
    const auto r = test::run_tandem(cmd, dir_);
    EXPECT_EQ(r.code, 0) << cmd;
    EXPECT_NE(r.out.find("Usage"), std::string::npos) << cmd << ": " << r.out;
  }
}

TEST_F(RsiCli, BadInputExitsTwo) {
  const auto bad_robot = test::run_tandem("rsi-check --robot nonsense --seconds 1", dir_);
  EXPECT_EQ(bad_robot.code, 2);
  EXPECT_NE(bad_robot.err.find("HOST:PORT"), std::string::npos) << bad_robot.err;
  EXPECT_EQ(test::run_tandem("rsi-check --robot 127.0.0.1:99999 --seconds 1", dir_).code, 2);
  EXPECT_EQ(test::run_tandem("fake-controller rsi ur5 --holdon 2 --seconds 1", dir_).code, 2);
  EXPECT_EQ(test::run_tandem("fake-controller rsi ur5 --period-ms 5 --seconds 1", dir_).code, 2);
  const auto r = test::run_tandem("fake-controller rsi no_such_robot --seconds 1", dir_);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("no_such_robot"), std::string::npos) << r.err;
  // A 7-axis robot cannot speak RSI's A1..A6.
  EXPECT_EQ(test::run_tandem("fake-controller rsi kuka_lwr4 --seconds 1", dir_).code, 2);
  // A file that is neither a scenario nor a robot: bad input, named.
  std::ofstream(dir_ / "garbage.yaml") << "\x01\x02 not yaml at all";
  const auto g = test::run_tandem("fake-controller rsi garbage.yaml --seconds 1", dir_);
  EXPECT_EQ(g.code, 2) << g.err;
  EXPECT_NE(g.err.find("garbage.yaml"), std::string::npos) << g.err;
}

// A scenario's cell.runtime gives the fake controller its defaults; an option given wins.
TEST_F(RsiCli, TheScenarioSetsTheFakeControllerAndOptionsOverrideIt) {
  std::ofstream(dir_ / "link.yaml")
      << "name: link\ncell:\n  seed: 4\n  runtime:\n    rsi: {period: 0.012}\n"
         "    fake_rsi: {latency: 0.002, late_limit: 7, holdon: 0}\n";
  const auto fake = [&](const std::string& options) {
    const auto r = test::run_tandem("fake-controller rsi link.yaml --kinematic --seconds 0.05 --json --port 1 " + options, dir_);
    EXPECT_EQ(r.code, 0) << r.err;
    return nlohmann::json::parse(r.out, nullptr, false);
  };
  const auto from_file = fake("");
  ASSERT_FALSE(from_file.is_discarded());
  EXPECT_EQ(from_file["period_ms"], 12.0);
  EXPECT_EQ(from_file["latency_ms"], 2.0);
  EXPECT_EQ(from_file["late_limit"], 7);
  EXPECT_EQ(from_file["holdon"], 0);
  EXPECT_EQ(from_file["seed"], 4);
  const auto overridden = fake("--late-limit 3 --holdon 1 --period-ms 4 --seed 9");
  ASSERT_FALSE(overridden.is_discarded());
  EXPECT_EQ(overridden["period_ms"], 4.0);
  EXPECT_EQ(overridden["latency_ms"], 2.0);  // not given: still the file's
  EXPECT_EQ(overridden["late_limit"], 3);
  EXPECT_EQ(overridden["holdon"], 1);
  EXPECT_EQ(overridden["seed"], 9);
}

TEST_F(RsiCli, CheckAgainstTheFakeControllerEndsWithStop) {
  const auto r = link("ur5 --kinematic --seconds 5", "--seconds 1 --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto check = nlohmann::json::parse(r.out);
  EXPECT_GE(check["answers"].get<int>(), 200);  // 1 s at 4 ms
  EXPECT_EQ(check["fault"], "none");
  EXPECT_EQ(check["malformed"].get<int>(), 0);
  EXPECT_GT(check["answer_latency_us_p50"].get<double>(), 0.0);
  const auto fc = fake_counters();
  EXPECT_EQ(fc["stop_reason"], "stop_requested");  // rsi-check's last answer asked for the stop
  EXPECT_GE(fc["answers"].get<int>(), 200);
}

TEST_F(RsiCli, ALinkFaultExitsOneNamingIt) {
  // Every <Rob> 6 ms late at 4 ms: answers miss their cycle; beyond 3 in a row the controller
  // stops sending, the check's driver times out.
  const auto r = link("ur5 --kinematic --latency-ms 6 --late-limit 3 --seconds 5", "--seconds 3");
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find("driver fault: timeout"), std::string::npos) << r.err;
  const auto fc = fake_counters();
  EXPECT_EQ(fc["stop_reason"], "late_limit");
  EXPECT_EQ(fc["max_late_in_row"].get<int>(), 4);
}

TEST_F(RsiCli, AWrongJointCountAtStartExitsTwoNamingBoth) {
  // A controller that sends 5 axes (bash's /dev/udp as the robot): a configuration mismatch.
  // Resent every 50 ms until the check exits: one datagram could arrive before it listens.
  std::ofstream(dir_ / "rob5.xml")
      << R"(<Rob Type="KUKA"><AIPos A1="0" A2="0" A3="0" A4="0" A5="0"/><IPOC>4</IPOC></Rob>)";
  const auto r = test::run_tandem(
      check_then_port("--seconds 1") +
          R"(while kill -0 $c 2>/dev/null; do bash -c "cat rob5.xml > /dev/udp/127.0.0.1/$port"; )"
          R"(sleep 0.05; done; wait $c)",
      dir_);
  const std::string err = check_err();
  EXPECT_EQ(r.code, 2) << err;
  EXPECT_NE(err.find("5 axes"), std::string::npos) << err;
  EXPECT_NE(err.find("6 axes"), std::string::npos) << err;
}

}  // namespace tandem::rsi_cli_test
