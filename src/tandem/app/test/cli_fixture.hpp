#pragma once
// Shared by the end-to-end CLI tests: run the real tandem binary in a scratch folder.
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

namespace tandem::test {

namespace fs = std::filesystem;

struct CliResult {
  int code;
  std::string out, err;
};

/// Runs the tandem binary with `args` in `cwd`, capturing stdout and stderr.
inline CliResult run_tandem(const std::string& args, const fs::path& cwd) {
  const fs::path err_file = cwd / "stderr.txt";
  const std::string cmd = "cd '" + cwd.string() + "' && '" + TANDEM_BINARY + "' " + args + " 2>'" +
                          err_file.string() + "'";
  FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  char buf[4096];
  std::size_t n;
  while ((n = fread(buf, 1, sizeof buf, p)) > 0) out.append(buf, n);
  const int status = pclose(p);
  std::ifstream e(err_file);
  std::stringstream ss;
  ss << e.rdbuf();
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out, ss.str()};
}

/// A fresh scratch folder per test (suite, test name and process id: unique across parallel test
/// processes and across checkouts).
class CliFixture : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    // The process id too: other checkouts on the machine run the same tests at the same time.
    dir_ = fs::temp_directory_path() / ("tandem_" + std::string(info->test_suite_name()) + "_" +
                                        info->name() + "_" + std::to_string(getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path write(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / name) << text;
    return dir_ / name;
  }
  fs::path dir_;
};

}  // namespace tandem::test
