// plcbc eval LAW (--x "x1,x2,..." | --points FILE.csv) [--locator auto|sequential|flat|bst|active-set]
#include <cstdio>
#include <iostream>
#include <memory>

#include "apps/command.h"
#include "common/errors.h"
#include "pwa/law_io.h"
#include "pwa/locate.h"
#include "pwa/state_parse.h"

namespace {

struct EvalArgs {
  std::string law, x, points, locator = "auto";
};

// One line per state: "REGION u0_1 ... u0_m" (region 0-based, as stored) or "outside".
void run_eval(const EvalArgs& a) {
  if (a.x.empty() == a.points.empty())
    throw plcbc::InputError("eval: give exactly one of --x and --points");
  const plcbc::PwaLaw law = plcbc::load_law(a.law);
  const std::vector<Eigen::VectorXd> states =
      a.x.empty() ? plcbc::read_states_csv(a.points, law.nx())
                  : std::vector<Eigen::VectorXd>{plcbc::parse_state(a.x, law.nx(), "--x")};
  const plcbc::PointLocator locator(law, plcbc::locator_from_name(a.locator, law, "--locator"));
  std::string out;
  char buf[40];
  for (const Eigen::VectorXd& x : states) {
    const int r = locator.locate(x);
    if (r == plcbc::kOutside) {
      out += "outside\n";
      continue;
    }
    out += std::to_string(r);
    const Eigen::VectorXd u = plcbc::region_u0(law, r, x);
    for (Eigen::Index i = 0; i < u.size(); ++i) {
      std::snprintf(buf, sizeof buf, " %.17g", u(i));
      out += buf;
    }
    out += "\n";
  }
  std::cout << out;
}

plcbc::cli::Registrar reg([](CLI::App& root) {
  auto args = std::make_shared<EvalArgs>();
  CLI::App* s = root.add_subcommand("eval", "Evaluate an explicit law at states");
  s->add_option("law", args->law, "Law file (.json or .bin, from plcbc solve)")->required();
  s->add_option("--x", args->x, "One state, comma-separated: \"x1,x2,...\"");
  s->add_option("--points", args->points, "CSV file, one state per line (header line optional)");
  s->add_option("--locator", args->locator,
                "Point location: auto (default: bst for small laws, else active-set), sequential, "
                "flat, bst, active-set (all give the same region)");
  s->callback([args] { run_eval(*args); });
});

}  // namespace
