#pragma once
#include <string>
#include <vector>

namespace plcbc::exp {

/// One training run: `plcbc train` with these arguments, in its own directory.
struct RunSpec {
  std::string env;          // pendulum | quadcopter | traffic
  std::string algo;         // a `plcbc train --algo` name (rl::parse_algo)
  double mass_error = 0.0;  // quadcopter only: the true mass is lower by this fraction
  int seed = 0;
  int episodes = 0;
  std::string law_path;  // explicit law to pass as --law (set by prepare_laws); empty = none
  std::string variant;   // configs/rl/<env>/variants/<variant>.yaml (`train --variant`), or
                         // empty for the algorithm's default form; names the series

  /// Directory name under DIR/runs/, e.g. "quadcopter__plcbc__eps0.1__s2". Runs shared between
  /// studies (quadcopter eps 0 in Fig. 3b and Fig. 4) have the same name and run once.
  std::string dir_name() const;
  /// The series this run belongs to in plots and tables: the variant's name, else the
  /// algorithm, plus "@eps" if eps != 0 or the study compares mass errors.
  std::string series(bool by_mass_error) const;
};

/// One of the paper's experiments: its runs, the series it compares, and what it plots.
struct StudySpec {
  std::string name;    // pendulum | quadcopter | quadcopter-mass-error | traffic
  std::string figure;  // file name of its training-curve figure, e.g. fig3a_pendulum.png
  std::string title;   // the paper's figure it reproduces
  bool by_mass_error = false;
  std::vector<RunSpec> runs;
};

/// The paper's settings (Section 6): pendulum M = 200, quadcopter and traffic M = 300, T = 200,
/// MPC horizon 3, seeds 0..K-1, the same budget for every learner. `episodes` > 0 overrides M.
/// Throws InputError for an unknown name; "all" gives the four studies.
std::vector<StudySpec> make_studies(const std::string& name, int seeds, int episodes = 0);

}  // namespace plcbc::exp
