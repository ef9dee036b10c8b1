#include "pwa/export_c.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "common/errors.h"
#include "control/problem_yaml.h"
#include "pwa/synthetic_laws.h"

namespace plcbc {
namespace {

namespace fs = std::filesystem;

// Reads "x_1 .. x_n" lines from stdin, prints "region u_1 .. u_m" with all digits.
constexpr const char* kDriver = R"(#include <stdio.h>
#include "law.h"
int main(void) {
  double x[TST_NX], u[TST_NU];
  int i;
  for (;;) {
    for (i = 0; i < TST_NX; ++i) if (scanf("%lf", &x[i]) != 1) return 0;
    for (i = 0; i < TST_NU; ++i) u[i] = 0.0;
    printf("%d", tst_eval(x, u));
    for (i = 0; i < TST_NU; ++i) printf(" %.17g", u[i]);
    printf("\n");
  }
}
)";

// Compiles the exported header with the system C compiler and compares it with the C++ locator
// on uniform states (some outside), facet points and lattice points.
void compile_and_compare(const PwaLaw& law, Locator locator) {
  CExportSettings s;
  s.prefix = "tst";
  s.locator = locator;
  const fs::path dir = fs::temp_directory_path() / ("plcbc_cexport_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::ofstream(dir / "law.h") << export_c(law, s);
  std::ofstream(dir / "main.c") << kDriver;
  const std::string cc = "cc -std=c99 -O2 -Wall -Wextra -pedantic -Werror -o " +
                         (dir / "eval").string() + " " + (dir / "main.c").string();
  ASSERT_EQ(std::system(cc.c_str()), 0) << cc;

  std::mt19937 gen(11);
  std::uniform_real_distribution<double> u(-1.1, 1.1);
  std::uniform_int_distribution<int> lattice(-4, 4);
  std::vector<Eigen::VectorXd> pts;
  const double scale = law.problem.theta_max(0);
  for (int i = 0; i < 3000; ++i)
    pts.push_back(scale * Eigen::VectorXd::NullaryExpr(law.nx(), [&] { return u(gen); }));
  for (int i = 0; i < 500; ++i)
    pts.push_back(scale * 0.25 *
                  Eigen::VectorXd::NullaryExpr(law.nx(), [&] { return lattice(gen); }));
  {
    std::ofstream in(dir / "points.txt");
    in.precision(17);
    for (const auto& x : pts) in << x.transpose() << "\n";
    // NaN in each component of an inside state: the C code returns -1 and leaves u alone.
    for (int j = 0; j < law.nx(); ++j) {
      for (int i = 0; i < law.nx(); ++i) in << (i == j ? "nan" : "0") << " ";
      in << "\n";
    }
  }
  const std::string run = (dir / "eval").string() + " < " + (dir / "points.txt").string() + " > " +
                          (dir / "out.txt").string();
  ASSERT_EQ(std::system(run.c_str()), 0);
  std::ifstream out(dir / "out.txt");
  int mismatches = 0, outside = 0;
  for (const auto& x : pts) {
    int region = -2;
    ASSERT_TRUE(out >> region);
    const int expect = locate_sequential(law, x);
    outside += expect == kOutside;
    if (region != expect) ++mismatches;
    Eigen::VectorXd uc(law.nu());
    for (int i = 0; i < law.nu(); ++i) out >> uc(i);
    if (expect >= 0) EXPECT_LE((uc - region_u0(law, expect, x)).cwiseAbs().maxCoeff(), 1e-12);
  }
  for (int j = 0; j < law.nx(); ++j) {
    int region = -2;
    ASSERT_TRUE(out >> region);
    EXPECT_EQ(region, kOutside) << "NaN in component " << j;
    Eigen::VectorXd uc(law.nu());
    for (int i = 0; i < law.nu(); ++i) out >> uc(i);
    EXPECT_EQ(uc.cwiseAbs().maxCoeff(), 0.0) << "u must be left untouched";
  }
  EXPECT_EQ(mismatches, 0);
  EXPECT_GT(outside, 0);
  fs::remove_all(dir);
}

TEST(ExportC, CompiledHeaderMatchesLocateWithTree) {
  compile_and_compare(synthetic::kuhn_law(2, 8, 21), Locator::Bst);
  compile_and_compare(synthetic::separable_law(3), Locator::Bst);
}

TEST(ExportC, CompiledHeaderMatchesLocateSequential) {
  compile_and_compare(synthetic::kuhn_law(3, 2, 22), Locator::Sequential);
}

TEST(ExportC, CompiledHeaderOfASolvedLawMatches) {
  // A law of the mpQP solver, exported both ways (one leaf is what the CLI writes for a law
  // too large for the BST; the full-size figure is in docs/pwa.md).
  const PwaLaw law = solve_complete_law(
      load_problem(std::string(PLCBC_SOURCE_DIR) + "/configs/double_integrator_n10.yaml"), "di");
  compile_and_compare(law, Locator::Sequential);
  compile_and_compare(law, Locator::Bst);
}

TEST(ExportC, RejectsBadPrefix) {
  CExportSettings s;
  s.prefix = "9lives";
  EXPECT_THROW(export_c(synthetic::separable_law(1), s), InputError);
  s.prefix = "a-b";
  EXPECT_THROW(export_c(synthetic::separable_law(1), s), InputError);
}

TEST(ExportC, TemplateRendering) {
  EXPECT_EQ(render_template("a {{X}} = {{{Y}}};", {{"X", "1"}, {"Y", "2, 3"}}), "a 1 = {2, 3};");
  EXPECT_THROW(render_template("{{Z}}", {{"X", "1"}}), std::logic_error);
}

}  // namespace
}  // namespace plcbc
