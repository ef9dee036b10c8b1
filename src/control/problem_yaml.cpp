#include "control/problem_yaml.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <limits>
#include <set>

#include "common/atomic_file.h"
#include "common/errors.h"
#include "common/yaml_keys.h"
#include "control/yaml_reader.h"

namespace plcbc {

using yaml_input::Reader;

MpcProblem parse_problem(const std::string& yaml_text, const std::string& origin) {
  YAML::Node root;
  try {
    root = load_yaml_bounded(yaml_text, origin);
  } catch (const YAML::Exception& e) {
    throw InputError(origin + ": malformed YAML: " + e.what());
  }
  if (!root.IsMap()) throw InputError(origin + ": expected a YAML mapping of problem fields");
  reject_duplicate_keys(root, origin);
  const Reader r{origin};
  static const std::set<std::string> known = {
      "name",          "A",        "B",     "c",     "Q",     "R",
      "horizon",       "terminal", "x_min", "x_max", "u_min", "u_max",
      "parameter_box", "kind"};
  if (const YAML::Node kind = root["kind"]) {
    if (!kind.IsScalar() || (kind.Scalar() != "mpc" && kind.Scalar() != "mpqp"))
      r.fail("kind", "expected mpc or mpqp");
    if (kind.Scalar() == "mpqp")
      r.fail("kind", "a general mpQP (kind: mpqp) where an MPC problem is needed");
  }
  for (const auto& kv : root) {
    const std::string key = kv.first.as<std::string>();
    if (key == "tracking" || key == "rate" || key == "soft_states")
      r.fail(key,
             "makes the problem a general mpQP (its parameter is no longer the state); "
             "this needs a regulator MPC problem");
    if (!known.count(key)) throw InputError(origin + ": unknown field '" + excerpt(key) + "'");
  }

  MpcProblem p;
  if (const YAML::Node name = root["name"]) {
    if (!name.IsScalar()) r.fail("name", "expected a string");
    p.name = name.Scalar();
  } else {
    p.name = "unnamed";
  }
  p.A = r.matrix(r.required(root, "A"), "A");
  p.B = r.matrix(r.required(root, "B"), "B");
  const Eigen::Index n = p.A.rows();
  p.c = root["c"] ? r.vector(root["c"], "c") : Eigen::VectorXd::Zero(n);
  p.Q = r.weight(r.required(root, "Q"), "Q");
  p.R = r.weight(r.required(root, "R"), "R");
  const YAML::Node hz = r.required(root, "horizon");
  try {
    p.horizon = hz.as<int>();
  } catch (const YAML::Exception&) {
    r.fail("horizon", "expected an integer");
  }
  p.x_min = r.vector(r.required(root, "x_min"), "x_min");
  p.x_max = r.vector(r.required(root, "x_max"), "x_max");
  p.u_min = r.vector(r.required(root, "u_min"), "u_min");
  p.u_max = r.vector(r.required(root, "u_max"), "u_max");
  if (const YAML::Node box = root["parameter_box"]) {
    if (!box.IsMap() || !box["min"] || !box["max"]) {
      r.fail("parameter_box", "expected {min: [...], max: [...]}");
    }
    for (const auto& kv : box) {
      const std::string key = kv.first.as<std::string>();
      if (key != "min" && key != "max")
        throw InputError(origin + ": unknown field 'parameter_box." + excerpt(key) + "'");
    }
    p.theta_min = r.vector(box["min"], "parameter_box.min");
    p.theta_max = r.vector(box["max"], "parameter_box.max");
  } else {
    p.theta_min = p.x_min;
    p.theta_max = p.x_max;
    if (!p.theta_min.allFinite() || !p.theta_max.allFinite()) {
      throw InputError(origin +
                       ": the x bounds are not all finite, so 'parameter_box' is required");
    }
  }

  p.terminal = TerminalKind::None;
  if (const YAML::Node t = root["terminal"]) {
    if (t.IsScalar() && t.Scalar() == "none") {
      p.terminal = TerminalKind::None;
    } else if (t.IsScalar() && t.Scalar() == "lqr") {
      p.terminal = TerminalKind::Lqr;
    } else if (t.IsSequence()) {
      p.terminal = TerminalKind::Matrix;
      p.P = r.weight(t, "terminal");
    } else {
      r.fail("terminal", "expected none, lqr or a matrix");
    }
  }
  try {
    complete_and_validate(p);
  } catch (const InputError& e) {
    throw InputError(origin + ": " + e.what());
  }
  return p;
}

MpcProblem load_problem(const std::string& path) { return parse_problem(read_file(path), path); }

}  // namespace plcbc
