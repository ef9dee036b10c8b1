#include "envs/rollout.h"

#include <iomanip>
#include <memory>
#include <sstream>

#include "common/atomic_file.h"
#include "common/errors.h"
#include "envs/action_check.h"
#include "envs/mpc_policy.h"
#include "pwa/law_io.h"
#include "pwa/locate.h"

namespace plcbc {

namespace {
RolloutRow take_step(Env& env, const Eigen::VectorXd& action, bool keep_state, StepResult* out) {
  RolloutRow row;
  if (keep_state) {
    row.state = env.state();
    row.info = env.info();
  }
  row.action = checked_clipped_action(env.name(), action, env.action_low(), env.action_high());
  StepResult r = env.step(action);
  row.reward = r.reward;
  row.terminated = r.terminated;
  row.truncated = r.truncated;
  row.violations = env.last_step_violations();
  if (out) *out = std::move(r);
  return row;
}

void add(RolloutResult& result, RolloutRow row, bool keep) {
  result.total_reward += row.reward;
  result.total_violations += row.violations;
  result.terminated = row.terminated;
  ++result.n_steps;
  if (keep) result.rows.push_back(std::move(row));
}
}  // namespace

RolloutResult run_episode(Env& env, Eigen::VectorXd observation, const StepPolicy& policy,
                          const StepHook& after_step, bool keep_rows, int max_steps) {
  const int limit = max_steps > 0 ? max_steps : env.max_steps();
  RolloutResult result;
  StepResult res;
  for (int k = 0; k < limit; ++k) {
    RolloutRow row = take_step(env, policy(env, observation), keep_rows, &res);
    if (after_step) after_step(row, res);
    observation = std::move(res.observation);
    add(result, std::move(row), keep_rows);
    if (res.terminated || res.truncated) break;
  }
  return result;
}

RolloutResult rollout_episode(Env& env, const EnvPolicy& policy, int max_steps) {
  return run_episode(
      env, Eigen::VectorXd(), [&](const Env& e, const Eigen::VectorXd&) { return policy(e); }, {},
      true, max_steps);
}

RolloutResult run_actions(Env& env, const std::vector<Eigen::VectorXd>& actions) {
  RolloutResult result;
  for (std::size_t k = 0; k < actions.size(); ++k) {
    try {
      add(result, take_step(env, actions[k], true, nullptr), true);
    } catch (const InputError& e) {
      throw InputError("action " + std::to_string(k + 1) + ": " + e.what());
    }
  }
  return result;
}

EnvPolicy zero_policy(const Env& env) {
  const Eigen::VectorXd a = env.action_from_mpc(Eigen::VectorXd::Zero(env.mpc_problem().nu()));
  return [a](const Env&) { return a; };
}

namespace {
EnvPolicy acting_on_parameter(const MpcProblem& problem) {
  auto mpc = std::make_shared<const MpcPolicy>(problem);
  return [mpc](const Env& e) { return e.action_from_mpc(mpc->u0(e.mpc_parameter())); };
}
}  // namespace

EnvPolicy implicit_mpc_policy(const Env& env) { return acting_on_parameter(env.mpc_problem()); }

EnvPolicy implicit_mpc_policy(const Env& env, const MpcProblem& problem, const std::string& origin) {
  const MpcProblem own = env.mpc_problem();
  if (problem.A.rows() != own.A.rows() || problem.B.cols() != own.B.cols()) {
    throw InputError(origin + ": the problem has " + std::to_string(problem.A.rows()) +
                     " states and " + std::to_string(problem.B.cols()) + " inputs; env '" +
                     env.name() + "' has " + std::to_string(own.A.rows()) + " and " +
                     std::to_string(own.B.cols()));
  }
  return acting_on_parameter(problem);
}

EnvPolicy explicit_law_policy(const std::string& law_path) {
  auto law = std::make_shared<PwaLaw>(load_law(law_path));
  law->problem.require_mpc(law_path + ": a rollout");
  // The locator that fits the law's size (pwa/locate.h), built once for the whole rollout.
  auto locator = std::make_shared<const PointLocator>(*law);
  return [law, locator, law_path](const Env& e) {
    const Eigen::VectorXd x = e.mpc_parameter();
    if (x.size() != law->nx()) {
      throw InputError(law_path + ": the law has " + std::to_string(law->nx()) +
                       " parameters, env '" + e.name() + "' has " + std::to_string(x.size()));
    }
    const int r = locator->locate(x);
    if (r == kOutside) {
      std::ostringstream msg;
      msg << law_path << ": state [" << x.transpose() << "] is in no region of the law";
      throw InputError(msg.str());
    }
    return e.action_from_mpc(region_u0(*law, r, x));
  };
}

std::string rollout_csv(const Env& env, const RolloutResult& result) {
  std::ostringstream out;
  out << std::setprecision(17);
  out << "step";
  for (const auto& n : env.state_names()) out << "," << n;
  for (const auto& n : env.action_names()) out << "," << n;
  out << ",reward,terminated,truncated,violations";
  for (const auto& n : env.info_names()) out << "," << n;
  out << "\n";
  for (std::size_t k = 0; k < result.rows.size(); ++k) {
    const RolloutRow& r = result.rows[k];
    out << k;
    for (Eigen::Index i = 0; i < r.state.size(); ++i) out << "," << r.state[i];
    for (Eigen::Index i = 0; i < r.action.size(); ++i) out << "," << r.action[i];
    out << "," << r.reward << "," << r.terminated << "," << r.truncated << "," << r.violations;
    for (Eigen::Index i = 0; i < r.info.size(); ++i) out << "," << r.info[i];
    out << "\n";
  }
  return out.str();
}

Eigen::VectorXd parse_number_list(const std::string& text, const std::string& what) {
  std::string s = text;
  for (char& ch : s) {
    if (ch == ',' || ch == '\t' || ch == ';') ch = ' ';
  }
  std::istringstream in(s);
  std::vector<double> v;
  for (std::string tok; in >> tok;) {
    std::size_t used = 0;
    double d = 0;
    try {
      d = std::stod(tok, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != tok.size()) throw InputError(what + ": '" + excerpt(tok) + "' is not a number");
    v.push_back(d);
  }
  if (v.empty()) throw InputError(what + ": no numbers given");
  return Eigen::Map<Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
}

std::vector<Eigen::VectorXd> read_actions(const std::string& path) {
  std::istringstream in(read_file(path));
  std::vector<Eigen::VectorXd> actions;
  int line_no = 0;
  for (std::string line; std::getline(in, line);) {
    ++line_no;
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    actions.push_back(parse_number_list(line, path + " line " + std::to_string(line_no)));
  }
  if (actions.empty()) throw InputError(path + ": no actions");
  return actions;
}

}  // namespace plcbc
