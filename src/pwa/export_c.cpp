#include "pwa/export_c.h"

#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>
#include <map>
#include <stdexcept>
#include <vector>

#include "common/errors.h"
#include "common/tolerances.h"
#include "pwa/templates/c_law_template.h"

namespace plcbc {

namespace {

// %.17g: C compilers round decimal literals correctly, so the tables hold the law's exact bits.
std::string number(double v) {
  if (!std::isfinite(v)) throw InputError("export: the law holds a non-finite number");
  if (v == 0.0 && std::signbit(v)) return "-0.0";  // %.17g's "-0" is the int 0, i.e. +0.0
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

// `empty_size` zeros for no values: C99 has no empty arrays (the entries are never read, but gcc's
// -Warray-bounds wants a whole row of a strided table).
template <class T>
std::string table(const std::vector<T>& values, int empty_size = 1) {
  std::string out;
  if (values.empty())
    for (int i = 0; i < empty_size; ++i) out += i ? ", 0" : "0";
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (i) out += (i % 8 == 0) ? ",\n    " : ", ";
    if constexpr (std::is_floating_point_v<T>)
      out += number(values[i]);
    else
      out += std::to_string(values[i]);
  }
  return out;
}


std::string upper(std::string s) {
  for (char& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return s;
}

// The name goes into a C comment: keep it printable and free of "*/".
std::string comment_safe(const std::string& s) {
  std::string out;
  for (char c : s) out += (std::isprint(static_cast<unsigned char>(c)) && c != '*') ? c : '_';
  return out;
}

// The tables of a "tree" that is one leaf holding every region in index order: the C search
// is then the sequential scan. Built directly (build_bst would bound every region by LPs
// first: minutes on a 70k-region law).
BstTree one_leaf(const PwaLaw& law) {
  BstTree t;
  t.nx = law.nx();
  t.root = -1;  // leaf 0
  t.leaf_start = {0, static_cast<std::int32_t>(law.regions.size())};
  for (std::size_t r = 0; r < law.regions.size(); ++r)
    t.leaf_regions.push_back(static_cast<std::int32_t>(r));
  t.stats.n_leaves = 1;
  return t;
}

// The signed axis code of a unit row h = +-e_j (+(j+1) or -(j+1)), else 0. Such rows (the
// parameter box, state bounds) are most rows of a large law; a literal costs the C compiler the
// same time and memory whatever its value, so they are stored as one table index each.
int unit_axis(const Eigen::Ref<const Eigen::RowVectorXd>& h) {
  int axis = 0;
  for (Eigen::Index j = 0; j < h.size(); ++j) {
    if (h(j) == 0.0) continue;  // +0.0 or -0.0
    if (axis != 0 || std::fabs(h(j)) != 1.0) return 0;
    axis = h(j) > 0 ? static_cast<int>(j) + 1 : -static_cast<int>(j) - 1;
  }
  return axis;
}

// Region r's rows H x <= k split in two: unit rows as indices into the distinct (axis, k) pairs,
// the other rows dense (h_1..h_NX, k). The order of rows within a region does not change which
// regions contain x, so the C code checks the cheap unit rows first.
struct RegionTables {
  std::vector<std::int32_t> unit_start{0}, unit_rows, unit_axis, dense_start{0};
  std::vector<double> unit_k, dense;
};

RegionTables region_tables(const PwaLaw& law) {
  RegionTables t;
  std::map<std::pair<int, std::uint64_t>, std::int32_t> unit_index;  // by (axis, bits of k)
  for (const CriticalRegion& cr : law.regions) {
    for (Eigen::Index i = 0; i < cr.H.rows(); ++i) {
      const int axis = unit_axis(cr.H.row(i));
      if (axis == 0) {
        for (Eigen::Index j = 0; j < cr.H.cols(); ++j) t.dense.push_back(cr.H(i, j));
        t.dense.push_back(cr.k(i));
        continue;
      }
      std::uint64_t bits;
      const double k = cr.k(i);
      std::memcpy(&bits, &k, sizeof bits);
      const auto [it, added] = unit_index.emplace(std::make_pair(axis, bits),
                                                  static_cast<std::int32_t>(t.unit_k.size()));
      if (added) {
        t.unit_axis.push_back(axis);
        t.unit_k.push_back(k);
      }
      t.unit_rows.push_back(it->second);
    }
    t.unit_start.push_back(static_cast<std::int32_t>(t.unit_rows.size()));
    t.dense_start.push_back(static_cast<std::int32_t>(t.dense.size() / (law.nx() + 1)));
  }
  if (t.dense.size() > static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max()))
    throw InputError("export: the law is too large for int offsets in C");
  return t;
}

}  // namespace

std::string render_template(const std::string& text,
                            const std::vector<std::pair<std::string, std::string>>& values) {
  std::string out;
  std::size_t pos = 0;
  for (;;) {
    const std::size_t open = text.find("{{", pos);
    if (open == std::string::npos) break;
    const std::size_t close = text.find("}}", open + 2);
    if (close == std::string::npos) throw std::logic_error("template: unclosed {{");
    // "{{{KEY}}}" in the template is a literal '{' then {{KEY}}.
    std::size_t key_open = open;
    while (text.compare(key_open + 2, 1, "{") == 0) ++key_open;
    out.append(text, pos, key_open - pos);
    const std::string key = text.substr(key_open + 2, close - key_open - 2);
    bool found = false;
    for (const auto& [k, v] : values)
      if (k == key) {
        out += v;
        found = true;
        break;
      }
    if (!found) throw std::logic_error("template: no value for {{" + key + "}}");
    pos = close + 2;
  }
  out.append(text, pos, std::string::npos);
  return out;
}

bool is_c_identifier(const std::string& s) {
  if (s.empty() || !(std::isalpha(static_cast<unsigned char>(s[0])) || s[0] == '_')) return false;
  for (char c : s)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_')) return false;
  return true;
}

std::string export_c(const PwaLaw& law, const CExportSettings& settings) {
  if (!is_c_identifier(settings.prefix))
    throw InputError("export: prefix '" + settings.prefix + "' is not a C identifier");
  const BstTree tree =
      settings.locator == Locator::Bst ? build_bst(law, settings.bst) : one_leaf(law);
  const RegionTables rt = region_tables(law);
  const int n = law.nx(), m = law.nu();
  std::vector<double> f0, g0;
  for (const CriticalRegion& r : law.regions) {
    for (int i = 0; i < m; ++i) {
      for (int j = 0; j < n; ++j) f0.push_back(r.F(i, j));
      g0.push_back(r.g(i));
    }
  }
  const Eigen::VectorXd &lo = law.problem.theta_min(), &hi = law.problem.theta_max();
  if (lo.size() != n || hi.size() != n || !lo.allFinite() || !hi.allFinite())
    throw InputError("export: the law's problem has no finite parameter box (theta_min, theta_max)");
  const double huge = std::numeric_limits<double>::max();
  // An absent or infinite input bound as -+DBL_MAX: the same clip of every finite u.
  auto bounds = [&](const Eigen::VectorXd& v, double none) {
    std::vector<double> out(static_cast<std::size_t>(m), none);
    if (v.size() == m)
      for (int i = 0; i < m; ++i)
        if (std::isfinite(v(i))) out[static_cast<std::size_t>(i)] = v(i);
    return out;
  };
  const std::vector<double> theta_min(lo.data(), lo.data() + n),
      theta_max(hi.data(), hi.data() + n);
  const std::string P = settings.prefix, PU = upper(settings.prefix);
  return render_template(
      templates::kCLawHeader,
      {{"PREFIX", P},
       {"PREFIX_UPPER", PU},
       {"GUARD", PU + "_LAW_H"},
       {"NAME", comment_safe(law.problem.name())},
       {"LOCATOR", settings.locator == Locator::Bst ? "binary search tree" : "sequential"},
       {"NX", std::to_string(n)},
       {"NU", std::to_string(m)},
       {"N_REGIONS", std::to_string(law.regions.size())},
       {"N_NODES", std::to_string(tree.stats.n_nodes)},
       {"N_LEAVES", std::to_string(tree.stats.n_leaves)},
       {"CONTAINMENT", number(tol::kContainment)},
       {"BAND", number(tree.band)},
       {"ROOT", std::to_string(tree.root)},
       {"N_UNIT", std::to_string(rt.unit_k.size())},
       {"UNIT_START", table(rt.unit_start)},
       {"UNIT_ROWS", table(rt.unit_rows)},
       {"UNIT_AXIS", table(rt.unit_axis)},
       {"UNIT_K", table(rt.unit_k)},
       {"DENSE_START", table(rt.dense_start)},
       {"DENSE", table(rt.dense, n + 1)},
       {"F0", table(f0)},
       {"G0", table(g0)},
       {"THETA_MIN", table(theta_min)},
       {"THETA_MAX", table(theta_max)},
       {"U_MIN", table(bounds(law.problem.output_min(), -huge))},
       {"U_MAX", table(bounds(law.problem.output_max(), huge))},
       {"PLANE", table(tree.plane)},
       {"CHILD", table(tree.child)},
       {"LEAF_START", table(tree.leaf_start)},
       {"LEAF_REGIONS", table(tree.leaf_regions)}});
}

}  // namespace plcbc
