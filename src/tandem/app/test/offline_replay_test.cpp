#include "tandem/app/offline_replay.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include <unistd.h>

namespace tandem::app {
namespace {

namespace fs = std::filesystem;

/// A folder laid out like the npm package three, with small modules in its builds' form.
class FakeThree : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("tandem-fake-three-" + std::to_string(::getpid()));
    fs::create_directories(dir_ / "build");
    fs::create_directories(dir_ / "examples/jsm/controls");
    write("build/three.core.js", "const _v = 1;\nclass Vector3 {}\nconst REVISION = '187';\n"
                                 "export { REVISION, Vector3 };\n");
    write("build/three.module.js",
          "import { Vector3, REVISION } from './three.core.js';\n"
          "export { Vector3 } from './three.core.js';\n"
          "const _v = 2;\nclass WebGLRenderer { constructor() { this.v = new Vector3(); } }\n"
          "export { REVISION, WebGLRenderer };\n");
    write("examples/jsm/controls/OrbitControls.js",
          "import {\n\tVector3,\n\tWebGLRenderer\n} from 'three';\n"
          "class OrbitControls { constructor() { this.r = new WebGLRenderer(); } }\n"
          "export { OrbitControls };\n");
  }
  void TearDown() override { fs::remove_all(dir_); }
  void write(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / name) << text;
  }
  fs::path dir_;
};

TEST_F(FakeThree, ModulesBecomeScopesWithTheirImportsPassedIn) {
  const std::string js = classic_three_script(dir_);
  // No module syntax is left, and each module's own names stay in its own scope (both define _v).
  EXPECT_EQ(js.find("\nimport "), std::string::npos);
  EXPECT_EQ(js.find("\nexport "), std::string::npos);
  EXPECT_NE(js.find("const core = (function () {\nconst _v = 1;"), std::string::npos) << js;
  EXPECT_NE(js.find("return { REVISION, Vector3 };"), std::string::npos) << js;
  EXPECT_NE(js.find("const main = (function ({ Vector3, REVISION }) {\n"), std::string::npos) << js;
  EXPECT_NE(js.find("return { REVISION, WebGLRenderer };\n})(core);"), std::string::npos) << js;
  EXPECT_NE(js.find("(function ({ Vector3, WebGLRenderer }) {\n"), std::string::npos) << js;
  EXPECT_NE(js.find("three.OrbitControls = OrbitControls;"), std::string::npos) << js;
}

TEST_F(FakeThree, RefusesOtherModuleForms) {
  write("build/three.module.js", "import * as core from './three.core.js';\n");
  EXPECT_THROW(classic_three_script(dir_), std::runtime_error);
  write("build/three.module.js", "import { Vector3 as V } from './three.core.js';\n");
  EXPECT_THROW(classic_three_script(dir_), std::runtime_error);
  write("build/three.module.js", "export default 1;\n");
  EXPECT_THROW(classic_three_script(dir_), std::runtime_error);
  fs::remove(dir_ / "build/three.core.js");
  try {
    classic_three_script(dir_);
    FAIL() << "no error for a missing file";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("three.core.js"), std::string::npos) << e.what();
  }
}

TEST(OfflineReplay, FramesAreCompactAndRounded) {
  const std::string m =
      R"({"t":0.02,"robot":[{"name":"link1","a":[0,0,0.1],"b":[0.123456,-0.00004,0.5],"radius":0.06}],)"
      R"("people":[[{"name":"torso","a":[1,0,1],"b":[1,0,1.4],"radius":0.15,"valid":true},)"
      R"({"name":"hand","a":[0.5,0.1,1],"b":[0.45,0.1,1],"radius":0.05,"valid":false}]],)"
      R"("closest":{"robot":[0.1,0,0.5],"person":[0.4,0.1,1],"distance":0.2345678},"d_s":0.15})";
  const std::string none = R"({"t":0.04,"robot":[],"people":[[]],"closest":null,"d_s":0.15})";
  const std::string js = replay_data_script({m, none});
  EXPECT_NE(js.find(R"("d_s":0.15,"robot":["link1"],"people":[["torso","hand"]])"),
            std::string::npos) << js;
  // 0.1 mm: 0.123456 -> 0.1235, -0.00004 -> 0 (not "-0"); distance to 0.01 mm.
  EXPECT_NE(js.find("[0.02,[0,0,0.1,0.1235,0,0.5,0.06],[[1,0,1,1,0,1.4,0.15,0.5,0.1,1,0.45,0.1,1,"
                    "0.05]],[1,0],[0.1,0,0.5,0.4,0.1,1,0.23457]]"),
            std::string::npos) << js;
  EXPECT_NE(js.find("[0.04,[],[[]],[],[]]"), std::string::npos) << js;
  EXPECT_THROW(replay_data_script({R"({"t":1})"}), std::runtime_error);
}

TEST(OfflineReplay, NoFramesNoReplay) {
  EXPECT_EQ(write_offline_replay(fs::temp_directory_path() / "tandem-never-written", {}, {}), "");
  EXPECT_FALSE(fs::exists(fs::temp_directory_path() / "tandem-never-written"));
}

}  // namespace
}  // namespace tandem::app
