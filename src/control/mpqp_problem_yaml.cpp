#include "control/mpqp_problem_yaml.h"

#include <yaml-cpp/yaml.h>

#include <set>

#include "common/errors.h"
#include "common/yaml_keys.h"
#include "control/yaml_reader.h"

namespace plcbc {

MpqpProblem parse_mpqp_problem(const std::string& yaml_text, const std::string& origin) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw InputError(origin + ": malformed YAML: " + e.what());
  }
  if (!root.IsMap()) throw InputError(origin + ": expected a YAML mapping of problem fields");
  reject_duplicate_keys(root, origin);
  const yaml_input::Reader r{origin};
  static const std::set<std::string> known = {
      "kind", "name", "H", "f", "F", "A", "b", "B", "theta_min", "theta_max", "output"};
  static const std::set<std::string> mpc_only = {
      "c", "Q", "R", "horizon", "terminal", "x_min", "x_max", "u_min", "u_max", "parameter_box"};
  for (const auto& kv : root) {
    const std::string key = kv.first.as<std::string>();
    if (mpc_only.count(key))
      r.fail(key,
             "is a field of the MPC problem file; a general mpQP (kind: mpqp) has H, f, F, "
             "A, b, B, theta_min, theta_max, output");
    if (!known.count(key)) throw InputError(origin + ": unknown field '" + excerpt(key) + "'");
  }
  const YAML::Node kind = r.required(root, "kind");
  if (!kind.IsScalar() || kind.Scalar() != "mpqp") r.fail("kind", "expected mpqp");

  MpqpProblem p;
  p.name = "unnamed";
  if (const YAML::Node name = root["name"]) {
    if (!name.IsScalar()) r.fail("name", "expected a string");
    p.name = name.Scalar();
  }
  p.H = r.weight(r.required(root, "H"), "H");
  p.A = r.matrix(r.required(root, "A"), "A");
  p.b = r.vector(r.required(root, "b"), "b");
  p.theta_min = r.vector(r.required(root, "theta_min"), "theta_min");
  p.theta_max = r.vector(r.required(root, "theta_max"), "theta_max");
  const Eigen::Index nz = p.H.rows(), nt = p.theta_min.size(), m = p.A.rows();
  p.f = root["f"] ? r.vector(root["f"], "f") : Eigen::VectorXd::Zero(nz);
  p.F = root["F"] ? r.matrix(root["F"], "F") : Eigen::MatrixXd::Zero(nz, nt);
  p.B = root["B"] ? r.matrix(root["B"], "B") : Eigen::MatrixXd::Zero(m, nt);
  p.output = static_cast<int>(nz);
  if (const YAML::Node out = root["output"]) {
    try {
      p.output = out.as<int>();
    } catch (const YAML::Exception&) {
      r.fail("output", "expected an integer in 1..nz");
    }
  }
  try {
    validate(p);
  } catch (const InputError& e) {
    throw InputError(origin + ": " + e.what());
  }
  return p;
}

}  // namespace plcbc
