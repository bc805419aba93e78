/// @file test_field_archive.cpp
/// One field list, four archives (spec/archive.hpp): the schema lists the
/// keys once; reading reports every problem at its node; writing and reading
/// back reproduce every field; the field-by-field comparison names a field
/// that the written form lost.
#include <gtest/gtest.h>

#include "resbed/errors.hpp"
#include "resbed/spec/archives.hpp"
#include "resbed/spec/node.hpp"
#include "resbed/spec/reader.hpp"
#include "resbed/spec/writer.hpp"
#include "resbed/spec/per_agent_list.hpp"
#include "tests/support/scenario_test_support.hpp"

namespace resbed::spec {
namespace {

enum class Colour { kRed, kBlue };
const Choices<Colour> kColours{"colour", {{"red", Colour::kRed}, {"blue", Colour::kBlue}}};

struct Probe {
  int agent = 0;
  Eigen::MatrixXd C;
};

struct Example {
  double gain = 1.0;
  int count = 3;
  Colour colour = Colour::kRed;
  std::string expr = "t";
  Eigen::MatrixXd K;
  Eigen::VectorXd x0;
  std::vector<Probe> probes;
  std::map<int, Eigen::MatrixXd> per;
  IntegratorSpec integrator;
  bool skip_gain_when_writing = false;  ///< a broken writer: gain is not written back
};

void example_fields(Archive& a, Example& s) {
  a.visit("gain", s.gain, field("a gain").positive().omit_if(s.skip_gain_when_writing));
  a.visit("count", s.count, field("how many").in_range(1, 5));
  a.visit("colour", s.colour, kColours, field("its colour"));
  a.visit("expr", s.expr, field("f(t)").muparser_expression());
  a.visit("K", s.K, field("designed").designed().shape(2, s.count, "2 x count"));
  if (a.reading()) s.x0 = Eigen::VectorXd::Zero(s.count);
  a.visit("x0", s.x0, field("x(0)").entries(s.count, "count"));
  visit_per_agent(a, "probes", s.probes, 2, "probe", [](Archive& a, Probe& p) {
    a.visit("C", p.C, field("its C").required().shape(1, -1, "1 x n"));
  }, field("one per agent"));
  a.visit_keyed("per", s.per, [](Archive& a, Eigen::MatrixXd& M, int) { a.visit("", M, field().shape(1, 1, "1 x 1")); },
                field("per id"));
  a.visit("integrator", s.integrator);
}

const FieldInfo& schema() {
  static const FieldInfo listed = [] {
    SchemaArchive a;
    Example probe;
    example_fields(a, probe);
    return a.schema();
  }();
  return listed;
}

Node yaml(const std::string& text) { return parse_yaml(text, "example.yaml"); }

Example read(const std::string& text, bool designing = false) {
  const Node n = yaml(text);
  ReadArchive a(n, "section", schema(), designing);
  Example s;
  example_fields(a, s);
  return s;
}

const char* kGood =
    "gain: 2\ncount: 2\ncolour: blue\nexpr: sin(t)\nK: [[1, 2], [3, 4]]\nx0: 1\n"
    "probes: [{agent: 2, C: [[1, 0]]}, {agent: 1, C: [[0, 1]]}]\nper: {3: [[5]]}\n";

std::vector<FieldValue> flat(Example s) {
  FieldListArchive a("section");
  example_fields(a, s);
  return a.values();
}

std::string written(Example s) {
  Writer w;
  w.begin_map();
  WriteArchive a(w);
  example_fields(a, s);
  w.end_map();
  return w.str();
}

TEST(FieldArchive, TheSchemaListsEveryKeyOnce) {
  const FieldInfo s = schema();
  EXPECT_EQ(s.keys(), (std::vector<std::string>{"gain", "count", "colour", "expr", "K", "x0", "probes", "per", "integrator"}));
  EXPECT_EQ(s.gain_keys(), std::vector<std::string>{"K"});
  EXPECT_EQ(s.child("probes")->children.front().keys(), (std::vector<std::string>{"agent", "C"}));
  EXPECT_EQ(s.child("integrator")->keys(), (std::vector<std::string>{"rtol", "atol", "max_internal_step", "max_num_steps"}));
  EXPECT_EQ(s.child("colour")->default_text, "red");
  const std::string text = describe_fields(s);
  EXPECT_NE(text.find("gain: number > 0, default 1: a gain\n"), std::string::npos) << text;
  EXPECT_NE(text.find("K: matrix, designed (a gains file may set it): designed\n"), std::string::npos) << text;
}

TEST(FieldArchive, ReadsTheFieldsAndSortsThePerAgentList) {
  const Example s = read(kGood);
  EXPECT_EQ(s.gain, 2.0);
  EXPECT_EQ(s.colour, Colour::kBlue);
  EXPECT_EQ(s.x0, Eigen::Vector2d(1, 1));
  ASSERT_EQ(s.probes.size(), 2u);
  EXPECT_EQ(s.probes[0].agent, 1);
  EXPECT_EQ(s.probes[0].C, (Eigen::MatrixXd(1, 2) << 0, 1).finished());
  EXPECT_EQ(s.per.at(3), Eigen::MatrixXd::Constant(1, 1, 5.0));
  EXPECT_EQ(s.integrator.rtol, IntegratorSpec{}.rtol);
}

TEST(FieldArchive, ReadingReportsEachProblemAtItsNode) {
  auto error = [](const std::string& text) {
    return test_support::expect_error([&] { read(text); });
  };
  const std::string probes = "probes: [{agent: 1, C: [[1]]}, {agent: 2, C: [[1]]}]\n";
  struct Case {
    std::string text, key, reason;
    int line;
  };
  for (const Case& c : std::vector<Case>{
           {"gian: 1\n" + probes, "section.gian", "unknown key (did you mean 'gain'?)", 1},
           {"gain: 0\n" + probes, "section.gain", "must be > 0, got 0", 1},
           {"count: 9\n" + probes, "section.count", "must be in 1..5, got 9", 1},
           {"colour: green\n" + probes, "section.colour", "unknown colour 'green' (supported: red, blue)", 1},
           {"expr: sin(\n" + probes, "section.expr", "does not parse", 1},
           {"count: 1\n" + probes, "section.K", "missing required key 'K'", 1},
           {"K: [[1]]\n" + probes, "section.K", "expected 2x3 (2 x count), got 1x1", 1},
           {"K: {zeros: [2, 3]}\nprobes: [{agent: 1, C: [[1]]}]\n", "section.probes",
            "expected one probe per agent (N = 2 from topology), got 1", 2},
           {"K: {zeros: [2, 3]}\nprobes: [{agent: 1, C: [[1]]}, {agent: 1, C: [[1]]}]\n", "section.probes[1].agent",
            "duplicate probe for agent 1 (also section.probes[0])", 2},
           {"K: {zeros: [2, 3]}\nprobes: [{agent: 1, C: [[1]]}, {agent: 2, Cc: [[1]]}]\n", "section.probes[1].Cc",
            "unknown key (did you mean 'C'?); allowed here: agent, C", 2},
           {"K: {zeros: [2, 3]}\nper: {x: [[1]]}\n" + probes, "section.per.x", "expected an integer", 2},
           {"K: {zeros: [2, 3]}\nintegrator: {rtol: -1}\n" + probes, "section.integrator.rtol", "must be > 0, got -1", 2},
       }) {
    SCOPED_TRACE(c.text);
    const ScenarioError e = error(c.text);
    EXPECT_EQ(e.key(), c.key) << e.what();
    EXPECT_EQ(e.line(), c.line) << e.what();
    EXPECT_NE(e.reason().find(c.reason), std::string::npos) << e.what();
  }
}

TEST(FieldArchive, DesignedGainsAreZerosWhileDesigning) {
  const Example s = read("count: 1\nprobes: [{agent: 1, C: [[1]]}, {agent: 2, C: [[1]]}]\n", /*designing=*/true);
  EXPECT_EQ(s.K, Eigen::MatrixXd::Zero(2, 1));
}

TEST(FieldArchive, WriteThenReadKeepsEveryField) {
  const Example a = read(kGood);
  const Example b = read(written(a));
  EXPECT_EQ(differences(flat(a), flat(b)), std::vector<std::string>{});
  EXPECT_EQ(written(b), written(a));
}

TEST(FieldArchive, AFieldTheWriterSkipsIsNamedByTheComparison) {
  Example a = read(kGood);
  a.skip_gain_when_writing = true;  // gain (2) is not written: it reads back as its default 1
  const std::string text = written(a);
  EXPECT_EQ(text.find("gain"), std::string::npos) << text;
  EXPECT_EQ(differences(flat(a), flat(read(text))), std::vector<std::string>{"section.gain: 2 != 1"});
}

TEST(FieldArchive, OriginsReportAtTheNearestWrittenKey) {
  const Node n = yaml(kGood);
  ReadArchive a(n, "section", schema(), false);
  Example s;
  example_fields(a, s);
  const FieldOrigins& at = a.origins();
  EXPECT_TRUE(at.has("probes[1].C"));
  EXPECT_FALSE(at.has("integrator"));
  const ScenarioError nested = test_support::expect_error([&] { at.fail("probes[1].C", "bad"); });
  EXPECT_EQ(nested.key(), "section.probes[1].C");
  EXPECT_EQ(nested.line(), 7);
  const ScenarioError absent = test_support::expect_error([&] { at.fail("integrator.rtol", "bad"); });
  EXPECT_EQ(absent.key(), "section.integrator.rtol");
  EXPECT_EQ(absent.line(), 1);  // the section itself
}

// A large structured matrix is written in the shorthand (so the resolved
// scenario of 128 agents, each with a 128 x 128 consensus gain, stays within
// the loader's node limit) and reads back to the same bits; a small or a
// dense one stays a list of rows.
TEST(MatrixWriter, LargeStructuredMatricesInShorthandThatReadsBackBitForBit) {
  auto written = [](const Eigen::MatrixXd& M) {
    Writer w;
    w.begin_map();
    w.key("M");
    w.matrix(M);
    w.end_map();
    return w.str();
  };
  auto read_back = [](const std::string& text) { return matrix(*parse_yaml(text, "t.yaml").find("M"), "M"); };
  Eigen::MatrixXd eye = Eigen::MatrixXd::Zero(128, 128);
  eye.diagonal().setConstant(-2.0);
  Eigen::MatrixXd diag = Eigen::MatrixXd::Zero(11, 11);
  for (int i = 0; i < 11; ++i) diag(i, i) = 0.1 * i;
  const Eigen::MatrixXd zeros = Eigen::MatrixXd::Zero(20, 7);
  Eigen::MatrixXd dense = eye;
  dense(0, 1) = 1.0;
  Eigen::MatrixXd small = Eigen::MatrixXd::Zero(8, 8);  // the flagship's L: stays rows
  small.diagonal().setConstant(-6.0);
  EXPECT_EQ(written(eye), "M: {eye: 128, scale: -2}");
  EXPECT_EQ(written(zeros), "M: {zeros: [20, 7]}");
  EXPECT_NE(written(diag).find("M: {diag: [0, 0.1"), std::string::npos) << written(diag);
  EXPECT_EQ(written(dense).find("eye"), std::string::npos);
  EXPECT_EQ(written(small).find("eye"), std::string::npos);
  for (const Eigen::MatrixXd& M : {eye, diag, zeros, dense, small}) {
    const Eigen::MatrixXd back = read_back(written(M));
    ASSERT_EQ(back.rows(), M.rows());
    ASSERT_EQ(back.cols(), M.cols());
    for (Eigen::Index i = 0; i < M.size(); ++i) {
      EXPECT_EQ(back.data()[i], M.data()[i]);
      EXPECT_EQ(std::signbit(back.data()[i]), std::signbit(M.data()[i]));
    }
  }
}

}  // namespace
}  // namespace resbed::spec
