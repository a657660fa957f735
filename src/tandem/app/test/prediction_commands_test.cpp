// The reaching-dataset loader (load_reaching_data): columns found by name, sizes and indices
// checked before they are used, dataset.json read by type.
#include "tandem/app/prediction_commands.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace tandem::app::reaching_data_test {  // named: the unity build joins test files

namespace fs = std::filesystem;

class ReachingData : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("tandem_reaching_" + std::string(info->name()) + "_" + std::to_string(getpid()));
    fs::remove_all(dir_);
    ReachingDataOptions o;
    o.out = dir_;
    o.seed = 4;
    o.people = 2;
    o.movements = 3;
    make_reaching_data(o);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::vector<std::string> lines(const std::string& file) const {
    std::ifstream in(dir_ / file);
    std::vector<std::string> out;
    for (std::string l; std::getline(in, l);) out.push_back(l);
    return out;
  }
  void write(const std::string& file, const std::vector<std::string>& ls) const {
    std::ofstream out(dir_ / file, std::ios::trunc);
    for (const auto& l : ls) out << l << "\n";
  }
  /// Rewrites a CSV with its columns in reverse order (header and every row alike).
  void reverse_columns(const std::string& file) const {
    auto ls = lines(file);
    for (auto& l : ls) {
      std::vector<std::string> cells;
      std::stringstream ss(l);
      for (std::string c; std::getline(ss, c, ',');) cells.push_back(c);
      std::reverse(cells.begin(), cells.end());
      l.clear();
      for (std::size_t i = 0; i < cells.size(); ++i) l += (i ? "," : "") + cells[i];
    }
    write(file, ls);
  }
  /// Replaces cell `column` (by header name) of data row `row` (0-based) of a CSV.
  void set_cell(const std::string& file, std::size_t row, const std::string& column,
                const std::string& value) const {
    auto ls = lines(file);
    std::vector<std::string> header;
    std::stringstream hs(ls[0]);
    for (std::string c; std::getline(hs, c, ',');) header.push_back(c);
    const auto col = static_cast<std::size_t>(std::find(header.begin(), header.end(), column) - header.begin());
    std::vector<std::string> cells;
    std::stringstream ss(ls[row + 1]);
    for (std::string c; std::getline(ss, c, ',');) cells.push_back(c);
    cells.at(col) = value;
    ls[row + 1].clear();
    for (std::size_t i = 0; i < cells.size(); ++i) ls[row + 1] += (i ? "," : "") + cells[i];
    write(file, ls);
  }
  std::string error_of() const {
    try {
      load_reaching_data(dir_);
    } catch (const ConfigError& e) {
      return e.what();
    } catch (const std::exception& e) {
      return std::string("not a ConfigError: ") + e.what();
    }
    return "(accepted)";
  }
  fs::path dir_;
};

bool same(const Vec3& a, const Vec3& b) {  // NaN (a dropout) equals NaN here
  for (int i = 0; i < 3; ++i)
    if (!(a[i] == b[i] || (std::isnan(a[i]) && std::isnan(b[i])))) return false;
  return true;
}

// Independent truth: the dataset as written, read with the writer's column order. Before the
// loader looked every column up by name it read from_y/from_z (and x/y, true_y/true_z) as the
// two columns after from_x wherever they were, and the person from column 0.
TEST_F(ReachingData, ReorderedColumnsReadTheSameDataset) {
  const ReachingDataset a = load_reaching_data(dir_);
  for (const char* f : {"people.csv", "movements.csv", "frames.csv"}) reverse_columns(f);
  const ReachingDataset b = load_reaching_data(dir_);
  ASSERT_EQ(a.sessions.size(), 2u);
  ASSERT_EQ(b.sessions.size(), a.sessions.size());
  EXPECT_EQ(b.seed, a.seed);
  long frames = 0;
  for (std::size_t i = 0; i < a.sessions.size(); ++i) {
    EXPECT_EQ(b.robot[i].phase, a.robot[i].phase);
    const auto& sa = a.sessions[i];
    const auto& sb = b.sessions[i];
    ASSERT_EQ(sb.movements.size(), sa.movements.size());
    for (std::size_t k = 0; k < sa.movements.size(); ++k) {
      EXPECT_EQ(sb.movements[k].index, sa.movements[k].index);
      EXPECT_EQ(sb.movements[k].target, sa.movements[k].target);
      EXPECT_EQ(sb.movements[k].t_start, sa.movements[k].t_start);
      EXPECT_EQ(sb.movements[k].t_end, sa.movements[k].t_end);
      EXPECT_TRUE(same(sb.movements[k].from, sa.movements[k].from)) << k;
      EXPECT_TRUE(same(sb.movements[k].to, sa.movements[k].to)) << k;
      EXPECT_EQ(sb.movements[k].corrected, sa.movements[k].corrected);
    }
    ASSERT_EQ(sb.frames.size(), sa.frames.size());
    for (std::size_t k = 0; k < sa.frames.size(); ++k, ++frames) {
      EXPECT_EQ(sb.frames[k].stamp, sa.frames[k].stamp);
      EXPECT_TRUE(same(sb.frames[k].measured, sa.frames[k].measured)) << k;
      EXPECT_TRUE(same(sb.frames[k].truth, sa.frames[k].truth)) << k;
      EXPECT_EQ(sb.frames[k].valid, sa.frames[k].valid);
      EXPECT_EQ(sb.frames[k].movement, sa.frames[k].movement);
    }
  }
  EXPECT_GT(frames, 50);
}

TEST_F(ReachingData, IndicesOutOfRangeAreRejectedWithFileAndLine) {
  set_cell("movements.csv", 1, "person", "7");  // 2 people
  std::string e = error_of();
  EXPECT_NE(e.find("movements.csv:3:"), std::string::npos) << e;
  EXPECT_NE(e.find("[0, 1]"), std::string::npos) << e;
  SetUp();
  set_cell("frames.csv", 4, "movement", "1e10");  // would overflow the int it is cast to
  e = error_of();
  EXPECT_NE(e.find("frames.csv:6:"), std::string::npos) << e;
  EXPECT_NE(e.find("'movement'"), std::string::npos) << e;
  SetUp();
  set_cell("frames.csv", 0, "valid", "0.5");
  e = error_of();
  EXPECT_NE(e.find("frames.csv:2:"), std::string::npos) << e;
  EXPECT_NE(e.find("0 or 1"), std::string::npos) << e;
  SetUp();
  auto ls = lines("people.csv");
  ls[0] += ",person";  // a second column of the same name: which one is meant?
  for (std::size_t i = 1; i < ls.size(); ++i) ls[i] += ",0";
  write("people.csv", ls);
  e = error_of();
  EXPECT_NE(e.find("people.csv"), std::string::npos) << e;
  EXPECT_NE(e.find("each column once"), std::string::npos) << e;
}

// json::value() throws nlohmann's own type_error for a key of another type; the loader checks
// the types itself, so a bad dataset.json is bad input like any other file.
TEST_F(ReachingData, DatasetJsonOfTheWrongShapeIsAConfigError) {
  for (const char* text : {"[1, 2]", "{\"format\": 1}", "{\"format\": \"tandem-reaching-data 1\", \"seed\": \"x\"}",
                           "{\"format\": \"tandem-reaching-data 1\", \"seed\": -3}", "{\"format\"", "7"}) {
    std::ofstream(dir_ / "dataset.json", std::ios::trunc) << text;
    const std::string e = error_of();
    EXPECT_EQ(e.find("not a ConfigError"), std::string::npos) << text << ": " << e;
    EXPECT_NE(e.find("dataset.json"), std::string::npos) << text << ": " << e;
  }
}

}  // namespace tandem::app::reaching_data_test
