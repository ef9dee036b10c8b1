#include "pwa/export_c.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <limits>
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

// Rows +-e_j of a law (the C header stores them as axis codes).
int count_unit_rows(const PwaLaw& law) {
  int count = 0;
  for (const CriticalRegion& cr : law.regions)
    for (Eigen::Index i = 0; i < cr.H.rows(); ++i) {
      const Eigen::RowVectorXd h = cr.H.row(i);
      count += (h.array() != 0.0).count() == 1 && h.cwiseAbs().maxCoeff() == 1.0;
    }
  return count;
}

// Compiles the exported header with the system C compiler and compares it with the C++ locator
// on uniform states in the parameter box widened 25 % (some outside), lattice points (the box
// facets and the synthetic laws' shared facets), points on and 0.5e-9 / 2e-9 off region facets
// (inside / outside the containment tolerance), then NaN and infinite states.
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
  std::uniform_real_distribution<double> u(-1.25, 1.25);
  std::uniform_int_distribution<int> lattice(-4, 4), region(0, static_cast<int>(law.regions.size()) - 1);
  std::vector<Eigen::VectorXd> pts;
  const Eigen::VectorXd mid = 0.5 * (law.problem.theta_max + law.problem.theta_min);
  const Eigen::VectorXd half = 0.5 * (law.problem.theta_max - law.problem.theta_min);
  for (int i = 0; i < 3000; ++i)
    pts.push_back(mid + half.cwiseProduct(Eigen::VectorXd::NullaryExpr(law.nx(), [&] { return u(gen); })));
  for (int i = 0; i < 500; ++i)
    pts.push_back(mid + 0.25 * half.cwiseProduct(
                                   Eigen::VectorXd::NullaryExpr(law.nx(), [&] { return lattice(gen); })));
  int facet_points = 0;
  for (int i = 0; i < 300; ++i) {
    const CriticalRegion& cr = law.regions[static_cast<std::size_t>(region(gen))];
    if (cr.chebyshev_center.size() != law.nx() || cr.H.rows() == 0) continue;
    const Eigen::Index row = static_cast<Eigen::Index>(gen() % static_cast<unsigned>(cr.H.rows()));
    const Eigen::VectorXd h = cr.H.row(row).transpose();
    const Eigen::VectorXd c = cr.chebyshev_center;
    const Eigen::VectorXd on = c + (cr.k(row) - h.dot(c)) / h.squaredNorm() * h;
    for (double off : {0.0, 0.5e-9, -0.5e-9, 2e-9, -2e-9}) pts.push_back(on + off / h.norm() * h);
    facet_points += 5;
  }
  // NaN and +-inf in each component of an inside state: the C code returns -1 and leaves u alone.
  std::vector<Eigen::VectorXd> non_finite;
  for (int j = 0; j < law.nx(); ++j)
    for (double v : {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
                     -std::numeric_limits<double>::infinity()}) {
      non_finite.push_back(mid);
      non_finite.back()(j) = v;
    }
  {
    std::ofstream in(dir / "points.txt");
    in.precision(17);
    for (const auto& x : pts) in << x.transpose() << "\n";
    for (const auto& x : non_finite) in << x.transpose() << "\n";  // "nan", "inf": scanf reads them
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
  for (const auto& x : non_finite) {
    int region = -2;
    ASSERT_TRUE(out >> region);
    EXPECT_EQ(region, kOutside) << x.transpose();
    // The C++ reference rejects NaN (InputError); no region of these bounded laws holds inf.
    if (!x.hasNaN()) EXPECT_EQ(locate_sequential(law, x), kOutside) << x.transpose();
    Eigen::VectorXd uc(law.nu());
    for (int i = 0; i < law.nu(); ++i) out >> uc(i);
    EXPECT_EQ(uc.cwiseAbs().maxCoeff(), 0.0) << "u must be left untouched";
  }
  EXPECT_EQ(mismatches, 0);
  EXPECT_GT(outside, 0);
  EXPECT_LT(outside, static_cast<int>(pts.size()));
  if (law.regions.front().chebyshev_center.size() == law.nx()) EXPECT_GT(facet_points, 0);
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

TEST(ExportC, CompiledHeaderOfALawWithManyUnitRowsMatches) {
  // The first 1000 regions the solver finds of the 12-state quadcopter law (the full law has
  // 70k regions, 57 % of its rows +-e_j: the parameter box and state bounds); the BST on its
  // first 50 (its build solves LPs: 70 s for 200 regions in 12-D).
  MpqpSettings settings;
  settings.region_limit = 1000;
  const PwaLaw law =
      solve_law(load_problem(std::string(PLCBC_SOURCE_DIR) + "/configs/quadcopter_n3.yaml"), settings);
  ASSERT_EQ(law.regions.size(), 1000u);
  int rows = 0;
  for (const CriticalRegion& cr : law.regions) rows += static_cast<int>(cr.H.rows());
  EXPECT_GT(count_unit_rows(law), rows / 3) << rows;
  compile_and_compare(law, Locator::Sequential);
  PwaLaw part = law;
  part.regions.resize(50);
  compile_and_compare(part, Locator::Bst);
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
