#pragma once
#include <string>
#include <vector>

#include "experiments/study.h"

namespace plcbc::exp {

/// Solves the explicit MPC of every environment some run needs, once, into DIR/laws/<env>.json
/// (atomic; an existing file is reused, so an interrupted reproduce does not solve again), and
/// sets each such run's law_path. The law depends on the MPC's model only: the quadcopter's
/// mass-error runs share the nominal law. Throws InputError if a solve does not finish.
void prepare_laws(std::vector<RunSpec>& runs, const std::string& out_dir, int threads);

}  // namespace plcbc::exp
