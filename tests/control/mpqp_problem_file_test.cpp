// The general mpQP file (kind: mpqp): defaults, the solver's form, and bad input naming its field.
#include <gtest/gtest.h>

#include "common/errors.h"
#include "control/mpqp_problem_yaml.h"
#include "control/problem_file.h"
#include "control/problem_yaml.h"

namespace plcbc {
namespace {

const char* kGood = R"(
kind: mpqp
name: two_by_two
H: [[2, 0], [0, 4]]
f: [1, -1]
F: [[1, 0, 2], [0, 1, 0]]
A: [[1, 1], [-1, 0]]
b: [3, 0]
B: [[0, 0, 1], [-1, 0, 0]]
theta_min: [0, -1, -1]
theta_max: [1, 1, 1]
output: 1
)";

std::string replace(std::string s, const std::string& from, const std::string& to) {
  const auto pos = s.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  return s.replace(pos, from.size(), to);
}

// An InputError from the problem-file reader naming the file and mentioning `needle`.
void expect_error(const std::string& yaml, const std::string& needle) {
  try {
    parse_problem_file(yaml, "g.yaml");
    FAIL() << "no error; expected one mentioning '" << needle << "'";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("g.yaml"), std::string::npos) << what;
    EXPECT_NE(what.find(needle), std::string::npos) << what;
  }
}

TEST(MpqpProblemFile, ReadsEveryFieldAndGivesTheSolversForm) {
  const ParametricProblem pp = parse_problem_file(kGood, "g.yaml");
  ASSERT_NE(pp.general(), nullptr);
  EXPECT_EQ(pp.mpc(), nullptr);
  EXPECT_STREQ(pp.kind(), "mpqp");
  EXPECT_EQ(pp.name(), "two_by_two");
  EXPECT_EQ(pp.n_parameters(), 3);
  EXPECT_EQ(pp.n_outputs(), 1);
  EXPECT_EQ(pp.n_vars(), 2);
  EXPECT_EQ(pp.output_min().size(), 0);  // a general mpQP's outputs are not clipped
  const MpQp qp = pp.mpqp();
  // (f + F theta)'z = f'z + theta'F'z: the MpQp's F (theta x z) is the file's F transposed.
  EXPECT_EQ(qp.F.rows(), 3);
  EXPECT_EQ(qp.F(2, 0), 2.0);
  EXPECT_EQ(qp.f(1), -1.0);
  EXPECT_EQ(qp.G(0, 1), 1.0);
  EXPECT_EQ(qp.W(0), 3.0);
  EXPECT_EQ(qp.E(0, 2), 1.0);
  EXPECT_EQ(qp.E(1, 0), -1.0);
  EXPECT_EQ(qp.nu, 1);
  EXPECT_EQ(qp.nx, 3);
}

TEST(MpqpProblemFile, OptionalFieldsDefaultToZeroAndEveryVariable) {
  const MpqpProblem p = parse_mpqp_problem(R"(
kind: mpqp
H: [2, 3]
A: [[1, 0]]
b: [1]
theta_min: [-1]
theta_max: [1]
)",
                                           "g.yaml");
  EXPECT_EQ(p.name, "unnamed");
  EXPECT_EQ(p.H(1, 1), 3.0);  // a list is the diagonal, as for the MPC weights
  EXPECT_TRUE(p.f.isZero());
  EXPECT_EQ(p.F.rows(), 2);
  EXPECT_EQ(p.F.cols(), 1);
  EXPECT_TRUE(p.F.isZero());
  EXPECT_TRUE(p.B.isZero());
  EXPECT_EQ(p.output, 2);
}

TEST(MpqpProblemFile, AnMpcFileStillReadsAsBeforeWithOrWithoutKind) {
  const std::string mpc = R"(
A: [[1]]
B: [[1]]
Q: 1
R: 1
horizon: 2
x_min: [-1]
x_max: [1]
u_min: [-1]
u_max: [1]
)";
  for (const std::string& text : {mpc, "kind: mpc\n" + mpc}) {
    const ParametricProblem pp = parse_problem_file(text, "m.yaml");
    ASSERT_NE(pp.mpc(), nullptr);
    EXPECT_EQ(pp.n_vars(), 2);
    EXPECT_EQ(pp.n_parameters(), 1);
  }
  // A command that needs an MPC problem refuses a general one, naming the field.
  try {
    parse_problem(kGood, "g.yaml");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("field 'kind'"), std::string::npos) << e.what();
  }
  // and an MPC field in a general file, or a general field in an MPC file, is refused by name.
  expect_error(replace(kGood, "output: 1", "horizon: 3"), "field 'horizon'");
  expect_error(std::string(kGood).replace(1, 11, ""), "field 'H'");  // no kind: an MPC file
  expect_error(mpc + "theta_min: [0]\n", "field 'theta_min'");
}

TEST(MpqpProblemFile, BadInputNamesTheField) {
  expect_error(replace(kGood, "B: [[0, 0, 1], [-1, 0, 0]]", "B: [[0, 1], [-1, 0]]"), "field 'B'");
  expect_error(replace(kGood, "F: [[1, 0, 2], [0, 1, 0]]", "F: [[1, 0], [0, 1]]"), "field 'F'");
  expect_error(replace(kGood, "output: 1", "output: 0"), "field 'output'");
  expect_error(replace(kGood, "output: 1", "output: 3"), "field 'output'");
  expect_error(replace(kGood, "output: 1", "output: two"), "field 'output'");
  expect_error(replace(kGood, "H: [[2, 0], [0, 4]]", "H: [[2, 0], [0, -4]]"), "field 'H'");
  expect_error(replace(kGood, "H: [[2, 0], [0, 4]]", "H: [[2, 1], [0, 4]]"), "symmetric");
  expect_error(replace(kGood, "H: [[2, 0], [0, 4]]", "H: [[2, 0, 0], [0, 4, 0]]"), "field 'H'");
  expect_error(replace(kGood, "theta_max: [1, 1, 1]", "theta_max: [1, -1, 1]"),
               "field 'theta_min'");
  expect_error(replace(kGood, "theta_max: [1, 1, 1]", "theta_max: [1, 1]"), "field 'theta_max'");
  expect_error(replace(kGood, "b: [3, 0]", "b: [.nan, 0]"), "field 'b'");
  expect_error(replace(kGood, "b: [3, 0]", "b: [3]"), "field 'b'");
  expect_error(replace(kGood, "f: [1, -1]", "f: [1, .inf]"), "field 'f'");
  expect_error(replace(kGood, "A: [[1, 1], [-1, 0]]", "A: [[1, 1, 0], [-1, 0, 0]]"), "field 'A'");
  expect_error(replace(kGood, "b: [3, 0]\n", ""), "'b'");
  // Finite numbers beyond kMaxProblemMagnitude (1e12), as for the MPC file.
  expect_error(replace(kGood, "b: [3, 0]", "b: [1e200, 0]"), "field 'b' has the entry 1e+200");
  expect_error(replace(kGood, "theta_max: [1, 1, 1]", "theta_max: [1, 1e13, 1]"),
               "field 'theta_max'");
  expect_error(replace(kGood, "H: [[2, 0], [0, 4]]", "H: [[1e300, 0], [0, 4]]"),
               "field 'H' has the entry");
  expect_error(replace(kGood, "kind: mpqp", "kind: lp"), "field 'kind'");
  expect_error(std::string(kGood) + "typo: 1\n", "unknown field 'typo'");
  expect_error(std::string(kGood) + "H: [[1]]\n", "duplicate key 'H'");
}

}  // namespace
}  // namespace plcbc
