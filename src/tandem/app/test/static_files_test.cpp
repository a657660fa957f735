#include "tandem/app/static_files.hpp"

#include <unistd.h>

#include <fstream>
#include <vector>

#include <gtest/gtest.h>

namespace tandem::app {
namespace {

namespace fs = std::filesystem;

/// web/ with index.html and js/app.js, a run folder with run.mcap, and outside both a secret
/// file plus symlinks to it (inside web/) and to the whole outside folder.
class StaticFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    base_ = fs::temp_directory_path() / ("tandem_static_" + std::to_string(getpid()));
    fs::remove_all(base_);
    fs::create_directories(base_ / "web" / "js");
    fs::create_directories(base_ / "run1");
    fs::create_directories(base_ / "outside");
    write(base_ / "web" / "index.html", "<html>");
    write(base_ / "web" / "js" / "app.js", "1");
    write(base_ / "web" / "a b.css", "x");
    write(base_ / "run1" / "run.mcap", "m");
    fs::create_directories(base_ / "npm" / "three" / "build");
    write(base_ / "npm" / "three" / "build" / "three.module.js", "3");
    write(base_ / "outside" / "secret.txt", "secret");
    fs::create_symlink(base_ / "outside" / "secret.txt", base_ / "web" / "link.txt");
    fs::create_directory_symlink(base_ / "outside", base_ / "web" / "out");
    roots_.web = base_ / "web";
    roots_.run = base_ / "run1";
    roots_.vendor = {{"three", base_ / "npm" / "three"}};
  }
  void TearDown() override { fs::remove_all(base_); }
  static void write(const fs::path& p, const std::string& s) { std::ofstream(p) << s; }
  std::optional<fs::path> get(std::string_view target) const {
    return resolve_static_path(target, roots_);
  }

  fs::path base_;
  StaticRoots roots_;
};

TEST_F(StaticFiles, ServesFilesUnderTheWebRootAndTheRunFolder) {
  const fs::path web = fs::canonical(base_ / "web");
  EXPECT_EQ(get("/"), web / "index.html");
  EXPECT_EQ(get("/index.html?run=1#x"), web / "index.html");
  EXPECT_EQ(get("/js/app.js"), web / "js" / "app.js");
  EXPECT_EQ(get("/a%20b.css"), web / "a b.css");  // a plain escape is decoded
  EXPECT_EQ(get("/run/run.mcap"), fs::canonical(base_ / "run1") / "run.mcap");
  EXPECT_EQ(get("/vendor/three/build/three.module.js"),
            fs::canonical(base_ / "npm" / "three") / "build" / "three.module.js");
}

TEST_F(StaticFiles, RefusesUnknownVendorsAndTraversalOutOfOne) {
  EXPECT_FALSE(get("/vendor/uplot/dist/uPlot.esm.js"));
  EXPECT_FALSE(get("/vendor/three"));
  EXPECT_FALSE(get("/vendor/three/../../outside/secret.txt"));
  EXPECT_FALSE(get("/vendor/three/%2e%2e/%2e%2e/outside/secret.txt"));
}

TEST_F(StaticFiles, RefusesTraversalPlainAndEncoded) {
  for (const char* t :
       {"/../outside/secret.txt", "/js/../../outside/secret.txt", "/%2e%2e/outside/secret.txt",
        "/%2E%2E/outside/secret.txt", "/.%2e/outside/secret.txt", "/js%2f..%2f..%2foutside/secret.txt",
        "/..%5coutside%5csecret.txt", "/run/../outside/secret.txt", "/run/%2e%2e/outside/secret.txt",
        "/./index.html", "//index.html", "/js//app.js"})
    EXPECT_FALSE(get(t)) << t;
}

TEST_F(StaticFiles, RefusesAbsoluteAndMalformedTargets) {
  const std::string abs = (base_ / "outside" / "secret.txt").string();
  for (const std::string& t :
       std::vector<std::string>{abs.substr(1), "http://127.0.0.1/index.html", "*", "", "/index.html%", "/index.html%2",
        "/index%zz.html", "/index.html%00", "/%252e%252e/outside/secret.txt"})
    EXPECT_FALSE(get(t)) << t;
  // `/` + an absolute path begins with an empty segment (`//tmp/...`).
  EXPECT_FALSE(get("/" + abs));
}

TEST_F(StaticFiles, RefusesSymlinksEvenToReadableFiles) {
  ASSERT_TRUE(fs::exists(base_ / "web" / "link.txt"));  // the link itself works
  EXPECT_FALSE(get("/link.txt"));
  EXPECT_FALSE(get("/out/secret.txt"));
}

TEST_F(StaticFiles, RefusesDirectoriesMissingFilesAndTheRunPrefixAlone) {
  EXPECT_FALSE(get("/js"));
  EXPECT_FALSE(get("/missing.html"));
  EXPECT_FALSE(get("/run"));
  EXPECT_FALSE(get("/run/"));  // index.html is not in the run folder
  StaticRoots no_run = roots_;
  no_run.run.clear();
  EXPECT_FALSE(resolve_static_path("/run/run.mcap", no_run));
}

TEST(PercentDecode, DecodesAndRejects) {
  EXPECT_EQ(percent_decode("/a%2Fb%41"), "/a/bA");
  EXPECT_FALSE(percent_decode("%4"));
  EXPECT_FALSE(percent_decode("%g0"));
  EXPECT_FALSE(percent_decode("a%00b"));
}

TEST(ContentType, ByExtension) {
  EXPECT_EQ(content_type_of("a.html"), "text/html; charset=utf-8");
  EXPECT_EQ(content_type_of("a.mjs"), "text/javascript; charset=utf-8");
  EXPECT_EQ(content_type_of("a.json"), "application/json");
  EXPECT_EQ(content_type_of("a.svg"), "image/svg+xml");
  EXPECT_EQ(content_type_of("a.png"), "image/png");
  EXPECT_EQ(content_type_of("a.csv"), "text/csv; charset=utf-8");
  EXPECT_EQ(content_type_of("run.mcap"), "application/octet-stream");
}

}  // namespace
}  // namespace tandem::app
