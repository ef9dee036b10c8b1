#include "pwa/law_io.h"

#include <algorithm>
#include <set>
#include <string>
#include <vector>

#include "common/atomic_file.h"
#include "common/errors.h"
#include "pwa/json_eigen.h"
#include "pwa/law_binary.h"
#include "pwa/law_check.h"

namespace plcbc {

namespace je = json_eigen;
using nlohmann::json;

namespace {

constexpr const char* kFormat = "plcbc-law";
constexpr int kVersion = 1;

// Status names in the file (snake_case, stable; independent of any display spelling).
const char* status_name(MpqpStatus s) {
  switch (s) {
    case MpqpStatus::Solved:
      return "solved";
    case MpqpStatus::Incomplete:
      return "incomplete";
    case MpqpStatus::TimeLimit:
      return "time_limit";
    case MpqpStatus::RegionLimit:
      return "region_limit";
    case MpqpStatus::EmptyParameterSet:
      return "empty_parameter_set";
    case MpqpStatus::Infeasible:
      return "infeasible";
  }
  return "solved";
}

MpqpStatus status_from_name(const std::string& s, const std::string& origin) {
  for (MpqpStatus v :
       {MpqpStatus::Solved, MpqpStatus::Incomplete, MpqpStatus::TimeLimit, MpqpStatus::RegionLimit,
        MpqpStatus::EmptyParameterSet, MpqpStatus::Infeasible})
    if (s == status_name(v)) return v;
  throw InputError(origin + ": field 'solver.status': unknown status \"" + s + "\"");
}

const char* terminal_name(TerminalKind t) {
  switch (t) {
    case TerminalKind::None:
      return "none";
    case TerminalKind::Lqr:
      return "lqr";
    case TerminalKind::Matrix:
      return "matrix";
  }
  return "none";
}

// Rejects keys the format does not define (a typo must not be silently ignored).
void check_keys(const json& j, const std::set<std::string>& allowed, const std::string& origin,
                const std::string& field) {
  if (!j.is_object())
    throw InputError(origin + ": field '" + field + "': expected an object, got " + j.type_name());
  for (auto it = j.begin(); it != j.end(); ++it)
    if (!allowed.count(it.key()))
      throw InputError(origin + ": unknown field '" + (field.empty() ? "" : field + ".") +
                       it.key() + "'");
}

int to_int(const json& j, const std::string& origin, const std::string& field) {
  return je::to_int(j, origin, field);
}

std::size_t to_count(const json& j, const std::string& origin, const std::string& field) {
  if (!j.is_number_unsigned())
    throw InputError(origin + ": field '" + field + "': expected a non-negative integer");
  return j.get<std::size_t>();
}

json region_to_json(const CriticalRegion& r) {
  return json{{"H", je::from_matrix(r.H)},
              {"k", je::from_vector(r.k)},
              {"F", je::from_matrix(r.F)},
              {"g", je::from_vector(r.g)},
              {"active_set", r.active_set},
              {"chebyshev_center", je::from_vector(r.chebyshev_center)},
              {"chebyshev_radius", je::from_double(r.chebyshev_radius)}};
}

CriticalRegion region_from_json(const json& j, int n, int n_vars, const std::string& origin,
                                const std::string& field) {
  check_keys(j, {"H", "k", "F", "g", "active_set", "chebyshev_center", "chebyshev_radius"}, origin,
             field);
  auto m = [&](const char* key) -> const json& { return je::member(j, key, origin, field); };
  auto f = [&](const char* key) { return field + "." + key; };
  CriticalRegion r;
  r.H = je::to_matrix(m("H"), -1, n, origin, f("H"));
  r.k = je::to_vector(m("k"), static_cast<int>(r.H.rows()), origin, f("k"));
  r.F = je::to_matrix(m("F"), n_vars, n, origin, f("F"));
  r.g = je::to_vector(m("g"), n_vars, origin, f("g"));
  r.active_set = je::to_int_list(m("active_set"), origin, f("active_set"));
  r.chebyshev_center = je::to_vector(m("chebyshev_center"), n, origin, f("chebyshev_center"));
  r.chebyshev_radius = je::to_double(m("chebyshev_radius"), origin, f("chebyshev_radius"));
  if (!r.H.allFinite() || !r.F.allFinite() || !r.g.allFinite())
    throw InputError(origin + ": field '" + field + "': H, F and g must be finite");
  return r;
}

json info_to_json(const MpqpInfo& info) {
  return json{{"status", status_name(info.status)}, {"seconds", je::from_double(info.solve_time_s)},
              {"regions", info.n_regions},          {"lps", info.n_lps},
              {"ldps", info.n_ldps},                {"explored", info.n_explored},
              {"threads", info.threads},            {"algorithm", to_string(info.algorithm)}};
}

MpqpInfo info_from_json(const json& j, const std::string& origin) {
  const std::string fld = "solver";
  // "ldps" and "algorithm" were added later: files without them are still read (their
  // explorer is then not recorded, and info keeps the default).
  check_keys(j, {"status", "seconds", "regions", "lps", "ldps", "explored", "threads", "algorithm"},
             origin, fld);
  auto m = [&](const char* key) -> const json& { return je::member(j, key, origin, fld); };
  MpqpInfo info;
  if (!m("status").is_string())
    throw InputError(origin + ": field 'solver.status': expected a string");
  info.status = status_from_name(m("status").get<std::string>(), origin);
  info.solve_time_s = je::to_double(m("seconds"), origin, "solver.seconds");
  info.n_regions = to_count(m("regions"), origin, "solver.regions");
  info.n_lps = to_count(m("lps"), origin, "solver.lps");
  info.n_explored = to_count(m("explored"), origin, "solver.explored");
  info.threads = to_int(m("threads"), origin, "solver.threads");
  if (j.contains("ldps")) info.n_ldps = to_count(j["ldps"], origin, "solver.ldps");
  if (j.contains("algorithm")) {
    const json& a = j["algorithm"];
    const auto algo = a.is_string() ? parse_mpqp_algorithm(a.get<std::string>()) : std::nullopt;
    if (!algo)
      throw InputError(origin + ": field 'solver.algorithm': expected one of combinatorial, "
                       "facet_ldp, reference");
    info.algorithm = *algo;
  }
  return info;
}

/// Where the parser is: one frame per open object (its keys so far, the current key) or array
/// (elements started so far), so an error can name the field, e.g. regions[3].k[1].
struct JsonCursor {
  struct Frame {
    bool object = true;
    std::set<std::string> keys;
    std::string key;
    long elements = 0;
  };
  std::vector<Frame> frames;

  std::string path() const {
    std::string p;
    for (std::size_t i = 0; i < frames.size(); ++i) {
      const Frame& f = frames[i];
      if (f.object) {
        if (!f.key.empty()) p += (p.empty() ? "" : ".") + f.key;
      } else {  // inner frames: the element holding the next frame; the top: the one being read
        p += "[" + std::to_string(i + 1 < frames.size() ? f.elements - 1 : f.elements) + "]";
      }
    }
    return p;
  }
  void element_starts() {
    if (!frames.empty() && !frames.back().object) ++frames.back().elements;
  }
};

/// json::parse, but a key repeated in one object is an error (nlohmann silently keeps the last)
/// and a number outside the double range (1e400) names its field.
json parse_strict(const std::string& text, const std::string& origin) {
  JsonCursor cur;
  const json::parser_callback_t track = [&](int, json::parse_event_t ev, json& parsed) {
    using E = json::parse_event_t;
    switch (ev) {
      case E::object_start:
      case E::array_start:
        cur.element_starts();
        cur.frames.push_back({ev == E::object_start, {}, {}, 0});
        break;
      case E::object_end:
      case E::array_end:
        if (!cur.frames.empty()) cur.frames.pop_back();
        break;
      case E::key: {
        JsonCursor::Frame& f = cur.frames.back();
        f.key = parsed.get<std::string>();
        if (!f.keys.insert(f.key).second)
          throw InputError(origin + ": duplicate key '" + cur.path() + "'");
        break;
      }
      case E::value:
        cur.element_starts();
        break;
    }
    return true;
  };
  try {
    return json::parse(text, track);
  } catch (const json::exception& e) {
    std::string where = cur.path();
    // A deeply nested file's path would make the message as long as the file: keep its ends.
    constexpr std::size_t kShown = 80;
    if (where.size() > 2 * kShown)
      where = where.substr(0, kShown) + "..." + where.substr(where.size() - kShown);
    throw InputError(origin + ": malformed JSON" +
                     (where.empty() ? std::string() : " in field '" + where + "'") + ": " +
                     e.what());
  }
}

}  // namespace

json mpc_problem_to_json(const MpcProblem& p) {
  json j{{"name", p.name},
         {"A", je::from_matrix(p.A)},
         {"B", je::from_matrix(p.B)},
         {"c", je::from_vector(p.c)},
         {"Q", je::from_matrix(p.Q)},
         {"R", je::from_matrix(p.R)},
         {"horizon", p.horizon},
         {"terminal", terminal_name(p.terminal)},
         {"x_min", je::from_vector(p.x_min)},
         {"x_max", je::from_vector(p.x_max)},
         {"u_min", je::from_vector(p.u_min)},
         {"u_max", je::from_vector(p.u_max)},
         {"parameter_box",
          json{{"min", je::from_vector(p.theta_min)}, {"max", je::from_vector(p.theta_max)}}}};
  if (p.terminal != TerminalKind::None) j["P"] = je::from_matrix(p.P);
  return j;
}

MpcProblem mpc_problem_from_json(const json& j, const std::string& origin) {
  const std::string fld = "problem";
  check_keys(j,
             {"name", "A", "B", "c", "Q", "R", "horizon", "terminal", "P", "x_min", "x_max",
              "u_min", "u_max", "parameter_box"},
             origin, fld);
  auto m = [&](const char* key) -> const json& { return je::member(j, key, origin, fld); };
  auto f = [&](const char* key) { return fld + "." + key; };
  MpcProblem p;
  if (j.contains("name")) {
    if (!j["name"].is_string())
      throw InputError(origin + ": field 'problem.name': expected a string");
    p.name = j["name"].get<std::string>();
  }
  p.A = je::to_matrix(m("A"), -1, -1, origin, f("A"));
  const int n = static_cast<int>(p.A.rows());
  if (n == 0 || p.A.cols() != n)
    throw InputError(origin + ": field 'problem.A': expected a non-empty square matrix");
  p.B = je::to_matrix(m("B"), n, -1, origin, f("B"));
  const int nu = static_cast<int>(p.B.cols());
  if (nu == 0) throw InputError(origin + ": field 'problem.B': expected at least one column");
  p.c = j.contains("c") ? je::to_vector(j["c"], n, origin, f("c")) : Eigen::VectorXd::Zero(n);
  p.Q = je::to_matrix(m("Q"), n, n, origin, f("Q"));
  p.R = je::to_matrix(m("R"), nu, nu, origin, f("R"));
  p.horizon = to_int(m("horizon"), origin, f("horizon"));
  if (p.horizon < 1) throw InputError(origin + ": field 'problem.horizon': must be >= 1");
  const json& term = m("terminal");
  const std::string t = term.is_string() ? term.get<std::string>() : "";
  if (t == "none") {
    p.terminal = TerminalKind::None;
  } else if (t == "lqr" || t == "matrix") {
    p.terminal = t == "lqr" ? TerminalKind::Lqr : TerminalKind::Matrix;
    p.P = je::to_matrix(m("P"), n, n, origin, f("P"));
  } else {
    throw InputError(origin +
                     ": field 'problem.terminal': expected \"none\", \"lqr\" or \"matrix\"");
  }
  p.x_min = je::to_vector(m("x_min"), n, origin, f("x_min"));
  p.x_max = je::to_vector(m("x_max"), n, origin, f("x_max"));
  p.u_min = je::to_vector(m("u_min"), nu, origin, f("u_min"));
  p.u_max = je::to_vector(m("u_max"), nu, origin, f("u_max"));
  const json& box = m("parameter_box");
  check_keys(box, {"min", "max"}, origin, f("parameter_box"));
  p.theta_min = je::to_vector(je::member(box, "min", origin, f("parameter_box")), n, origin,
                              f("parameter_box.min"));
  p.theta_max = je::to_vector(je::member(box, "max", origin, f("parameter_box")), n, origin,
                              f("parameter_box.max"));
  if (!p.theta_min.allFinite() || !p.theta_max.allFinite() ||
      (p.theta_min.array() > p.theta_max.array()).any())
    throw InputError(origin + ": field 'problem.parameter_box': expected finite min <= max");
  return p;
}

namespace {

json general_problem_to_json(const MpqpProblem& p) {
  return json{{"kind", "mpqp"},
              {"name", p.name},
              {"H", je::from_matrix(p.H)},
              {"f", je::from_vector(p.f)},
              {"F", je::from_matrix(p.F)},
              {"A", je::from_matrix(p.A)},
              {"b", je::from_vector(p.b)},
              {"B", je::from_matrix(p.B)},
              {"theta_min", je::from_vector(p.theta_min)},
              {"theta_max", je::from_vector(p.theta_max)},
              {"output", p.output}};
}

MpqpProblem general_problem_from_json(const json& j, const std::string& origin) {
  const std::string fld = "problem";
  check_keys(j, {"kind", "name", "H", "f", "F", "A", "b", "B", "theta_min", "theta_max", "output"},
             origin, fld);
  auto m = [&](const char* key) -> const json& { return je::member(j, key, origin, fld); };
  auto f = [&](const char* key) { return fld + "." + key; };
  MpqpProblem p;
  if (!m("name").is_string())
    throw InputError(origin + ": field 'problem.name': expected a string");
  p.name = m("name").get<std::string>();
  p.H = je::to_matrix(m("H"), -1, -1, origin, f("H"));
  const int nz = static_cast<int>(p.H.rows());
  p.theta_min = je::to_vector(m("theta_min"), -1, origin, f("theta_min"));
  const int nt = static_cast<int>(p.theta_min.size());
  p.theta_max = je::to_vector(m("theta_max"), nt, origin, f("theta_max"));
  p.f = je::to_vector(m("f"), nz, origin, f("f"));
  p.F = je::to_matrix(m("F"), nz, nt, origin, f("F"));
  p.A = je::to_matrix(m("A"), -1, nz, origin, f("A"));
  const int nc = static_cast<int>(p.A.rows());
  p.b = je::to_vector(m("b"), nc, origin, f("b"));
  p.B = je::to_matrix(m("B"), nc, nt, origin, f("B"));
  p.output = to_int(m("output"), origin, f("output"));
  try {
    validate(p);
  } catch (const InputError& e) {
    throw InputError(origin + ": problem: " + e.what());
  }
  return p;
}

}  // namespace

json problem_to_json(const ParametricProblem& p) {
  return p.mpc() ? mpc_problem_to_json(*p.mpc()) : general_problem_to_json(*p.general());
}

ParametricProblem problem_from_json(const json& j, const std::string& origin) {
  if (j.is_object() && j.contains("kind")) {
    if (j["kind"] != "mpqp")
      throw InputError(origin +
                       ": field 'problem.kind': expected \"mpqp\" (an MPC problem has "
                       "no kind)");
    return general_problem_from_json(j, origin);
  }
  return mpc_problem_from_json(j, origin);
}

json law_to_json(const PwaLaw& law) {
  json regions = json::array();
  for (const auto& r : law.regions) regions.push_back(region_to_json(r));
  return json{{"format", kFormat},
              {"version", kVersion},
              {"problem", problem_to_json(law.problem)},
              {"regions", std::move(regions)},
              {"solver", info_to_json(law.info)}};
}

PwaLaw law_from_json(const json& j, const std::string& origin) {
  check_keys(j, {"format", "version", "problem", "regions", "solver"}, origin, "");
  auto m = [&](const char* key) -> const json& { return je::member(j, key, origin, ""); };
  if (m("format") != kFormat)
    throw InputError(origin + ": field 'format': expected \"" + kFormat + "\"");
  if (m("version") != kVersion)
    throw InputError(origin + ": field 'version': this program reads version " +
                     std::to_string(kVersion) + ", got " + m("version").dump());
  PwaLaw law;
  law.problem = problem_from_json(m("problem"), origin);
  const int n = law.problem.n_parameters();
  const int n_vars = law.problem.n_vars();
  const json& regions = m("regions");
  if (!regions.is_array()) throw InputError(origin + ": field 'regions': expected a list");
  law.regions.reserve(regions.size());
  for (std::size_t i = 0; i < regions.size(); ++i)
    law.regions.push_back(
        region_from_json(regions[i], n, n_vars, origin, "regions[" + std::to_string(i) + "]"));
  law.info = info_from_json(m("solver"), origin);
  validate_law(law, origin);
  return law;
}

bool is_binary_law_path(const std::string& path) {
  return path.size() >= 4 && path.compare(path.size() - 4, 4, ".bin") == 0;
}

void save_law(const PwaLaw& law, const std::string& path) {
  write_file_atomic(path, is_binary_law_path(path) ? law_to_binary(law)
                                                   : law_to_json(law).dump() + "\n");
}

PwaLaw load_law(const std::string& path) {
  const std::string text = read_file(path);  // one read, regular files only, bounded
  if (is_binary_law(text)) return law_from_binary(text, path);
  return law_from_json(parse_strict(text, path), path);
}

}  // namespace plcbc
