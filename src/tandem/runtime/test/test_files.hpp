#pragma once
/// Files of the runtime tests: a temporary path of their own, and a file's text.
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

namespace tandem::runtime::test_files {

/// Per process and test: test runs of other checkouts (and ctest -j) write at the same time.
inline std::filesystem::path temp(const char* name) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  return std::filesystem::temp_directory_path() /
         (std::to_string(::getpid()) + "_" + (info != nullptr ? info->name() : "") + "_" + name);
}

inline std::string text_of(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace tandem::runtime::test_files
