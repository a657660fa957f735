#include "tandem/core/config.hpp"

#include <gtest/gtest.h>

namespace tandem {
namespace {

struct InnerParams {
  double gain = 2.0;
  template <class V>
  void visit(V& v) {
    v("gain", gain, Range::positive(), "1/s");
  }
};

struct DemoParams {
  double bandwidth_hz = 15.0;
  int delay_cycles = 2;
  bool enabled = true;
  std::string mode = "pd";
  Vec3 offset{0, 0, 0};
  InnerParams inner;
  template <class V>
  void visit(V& v) {
    v("bandwidth_hz", bandwidth_hz, Range::open_closed(0, 200), "Hz");
    v("delay_cycles", delay_cycles, Range::closed(0, 10));
    v("enabled", enabled);
    v("mode", mode, {"pd", "pid"});
    v("offset", offset, Range::closed(-1, 1), "m");
    v.section("inner", inner);
  }
};

DemoParams read(const std::string& text) {
  const ConfigNode root = ConfigNode::parse_string(text, "demo.yaml");
  DemoParams p;
  read_params(root, p);
  root.check_no_unknown_keys();
  return p;
}

std::string error_of(const std::string& text) {
  try {
    read(text);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(Config, ReadsValuesAndKeepsDefaults) {
  const DemoParams p =
      read("bandwidth_hz: 20\nmode: pid\noffset: [0.1, 0, -0.2]\ninner: {gain: 3}\n");
  EXPECT_EQ(p.bandwidth_hz, 20.0);
  EXPECT_EQ(p.delay_cycles, 2);
  EXPECT_EQ(p.mode, "pid");
  EXPECT_EQ(p.offset.z(), -0.2);
  EXPECT_EQ(p.inner.gain, 3.0);
}

TEST(Config, UnknownKeyNamesFileKeyAndLine) {
  const std::string e = error_of("bandwidth_hz: 20\ninner:\n  gian: 3\n");
  EXPECT_NE(e.find("demo.yaml:3"), std::string::npos) << e;
  EXPECT_NE(e.find("inner.gian"), std::string::npos) << e;
  EXPECT_NE(e.find("unknown key"), std::string::npos) << e;
  EXPECT_NE(e.find("did you mean 'gain'?"), std::string::npos) << e;
  EXPECT_NE(e.find("keys allowed here: gain"), std::string::npos) << e;
}

TEST(Config, OutOfRangeNamesValueAndRange) {
  const std::string e = error_of("bandwidth_hz: 250\n");
  EXPECT_NE(e.find("bandwidth_hz"), std::string::npos) << e;
  EXPECT_NE(e.find("'250'"), std::string::npos) << e;
  EXPECT_NE(e.find("(0, 200]"), std::string::npos) << e;
}

TEST(Config, WrongTypesAreErrors) {
  EXPECT_NE(error_of("bandwidth_hz: fast\n").find("a number"), std::string::npos);
  EXPECT_NE(error_of("delay_cycles: 1.5\n").find("an integer"), std::string::npos);
  EXPECT_NE(error_of("enabled: maybe\n").find("true or false"), std::string::npos);
  EXPECT_NE(error_of("mode: pi\n").find("one of 'pd' 'pid'"), std::string::npos);
  EXPECT_NE(error_of("offset: [1, 2]\n").find("a list of 3 numbers"), std::string::npos);
  EXPECT_NE(error_of("bandwidth_hz: .nan\n").find("finite"), std::string::npos);
  EXPECT_NE(error_of("inner: 5\n").find("a map"), std::string::npos);
}

TEST(Config, SyntaxErrorAndMissingFile) {
  EXPECT_NE(error_of("a: [1, 2\n").find("invalid YAML"), std::string::npos);
  try {
    ConfigNode::parse_file("/nonexistent/x.yaml");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot open"), std::string::npos);
  }
}

TEST(Config, AnglesInRadiansOrDegrees) {
  const ConfigNode root = ConfigNode::parse_string("a_deg: 90\nb: 0.5\nc_deg: [0, 180]\n", "x");
  EXPECT_NEAR(root.angle("a"), M_PI / 2, 1e-15);
  EXPECT_EQ(root.angle("b"), 0.5);
  const auto c = root.angles("c", 2);
  EXPECT_NEAR(c[1], M_PI, 1e-15);
  root.check_no_unknown_keys();
  const ConfigNode both = ConfigNode::parse_string("a: 1\na_deg: 90\n", "x");
  EXPECT_THROW(both.angle("a"), ConfigError);
  // Ranges are given in rad and checked in the unit written.
  const ConfigNode big = ConfigNode::parse_string("a_deg: 200\n", "x");
  EXPECT_THROW(big.angle("a", Range::closed(-M_PI, M_PI)), ConfigError);
}

TEST(Config, ValidatorChecksStructsBuiltInCode) {
  DemoParams p;
  EXPECT_NO_THROW(validate_params(p, "DemoParams"));
  p.inner.gain = -1;
  try {
    validate_params(p, "DemoParams");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), "inner.gain");
    EXPECT_EQ(e.file(), "DemoParams");
  }
}

TEST(Config, WriterRoundTripsThroughReader) {
  DemoParams p;
  p.bandwidth_hz = 42;
  p.inner.gain = 7;
  p.offset = {0.1, 0.2, 0.3};
  YAML::Emitter out;
  out << params_to_yaml(p);
  const DemoParams q = read(out.c_str());
  EXPECT_EQ(q.bandwidth_hz, 42);
  EXPECT_EQ(q.inner.gain, 7);
  EXPECT_EQ(q.offset, p.offset);
}

}  // namespace
}  // namespace tandem

namespace tandem {
namespace {

TEST(Config, ListWhereAMapBelongsIsAnError) {
  // e.g. `origin: [0, 0, 0.3]` instead of `origin: {xyz: [0, 0, 0.3]}`
  const ConfigNode root = ConfigNode::parse_string("origin: [0, 0, 0.3]\n", "r.yaml");
  const ConfigNode origin = root.at("origin");
  EXPECT_THROW(origin.has("xyz"), ConfigError);
  EXPECT_THROW(origin.vec3("xyz", Vec3::Zero()), ConfigError);
}

std::string parse_error(const std::string& text) {
  try {
    ConfigNode::parse_string(text, "s.yaml").check_no_unknown_keys();
  } catch (const ConfigError& e) {
    return e.what();
  } catch (const std::exception& e) {
    return std::string("not a ConfigError: ") + e.what();
  }
  return "(accepted)";
}

// yaml-cpp's own "bad conversion" (no file name) escaped from the key walk before.
TEST(Config, NonScalarKeysAreRejectedWithFileAndLine) {
  const std::string e = parse_error("a: 1\n? [a]\n: 1\n");
  EXPECT_NE(e.find("s.yaml:2:"), std::string::npos) << e;
  EXPECT_NE(e.find("plain key name"), std::string::npos) << e;
  EXPECT_NE(parse_error("m:\n  ? {b: 2}\n  : 3\n").find("s.yaml:2:"), std::string::npos);
  EXPECT_NE(parse_error("~: 1\n").find("plain key name"), std::string::npos);
}

// yaml-cpp keeps the first of two equal keys and silently ignores the second.
TEST(Config, RepeatedKeysAreRejectedNamingBothLines) {
  const std::string e = parse_error("a: 1\nb:\n  c: 1\n  c: 2\n");
  EXPECT_NE(e.find("s.yaml:4:"), std::string::npos) << e;
  EXPECT_NE(e.find("'b.c'"), std::string::npos) << e;
  EXPECT_NE(e.find("first given on line 3"), std::string::npos) << e;
  EXPECT_EQ(parse_error("a: {c: 1}\nb: {c: 1}\n").find("repeated"), std::string::npos);  // other maps
}

// An alias shares a node between keys; `&a [*a]` is a cyclic tree that a walk never leaves.
TEST(Config, AliasesAndSecondDocumentsAreRejected) {
  EXPECT_NE(parse_error("a: &x [1]\nb: *x\n").find("s.yaml:2: YAML aliases"), std::string::npos);
  EXPECT_NE(parse_error("a: &x [*x]\n").find("aliases"), std::string::npos);
  EXPECT_NE(parse_error("a: 1\n---\nb: 2\n").find("more than one YAML document"), std::string::npos);
  // One document; an anchor nobody refers to is harmless.
  EXPECT_EQ(ConfigNode::parse_string("---\na: &x 1\n", "s.yaml").number("a"), 1.0);
}

// yaml-cpp needs about 1 s per MB: files of 400 kB and 204 kB (repeated lines, found by the
// fuzz test) took 1.35 s and 1.1 s on the loaded machine; the size is checked before parsing.
TEST(Config, OversizedFilesAreRejectedBeforeParsing) {
  std::string big = "shapes:\n";
  while (big.size() <= 128 * 1024) big += "  - {type: cylinder, from: [0, 0, 0], to: [0, 0, 0.014], radius: 0.0375}\n";
  EXPECT_NE(parse_error(big).find("at most 131072"), std::string::npos);
  big.resize(100 * 1024);
  big = big.substr(0, big.rfind('\n') + 1);
  EXPECT_EQ(parse_error(big).find("at most 262144"), std::string::npos);  // below the cap: parsed
}

// A quoted value is one printable line of bounded length, whatever bytes the file holds.
TEST(Config, MessagesAreOneLineAndBounded) {
  const std::string value = "x\ny\rz" + std::string(5000, 'v');
  const ConfigError e("f.yaml", "k", value, "a short value", 0);
  const std::string m = e.what();
  EXPECT_EQ(m.find('\n'), std::string::npos) << m;
  EXPECT_EQ(m.find('\r'), std::string::npos) << m;
  EXPECT_NE(m.find("x\\ny\\rz"), std::string::npos) << m;
  EXPECT_LT(m.size(), 400u) << m;
  EXPECT_NE(m.find("expected a short value"), std::string::npos) << m;  // what is allowed survives
  EXPECT_EQ(e.value(), value);  // the raw value stays available to code
}

}  // namespace
}  // namespace tandem
