#include "pwa/export_c.h"

#include <cctype>
#include <cmath>
#include <cstdio>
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
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

template <class T>
std::string table(const std::vector<T>& values) {
  if (values.empty()) return "0";  // C99 has no empty arrays; the entry is never read
  std::string out;
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (i) out += (i % 8 == 0) ? ",\n    " : ", ";
    if constexpr (std::is_floating_point_v<T>)
      out += number(values[i]);
    else
      out += std::to_string(values[i]);
  }
  return out;
}

bool is_c_identifier(const std::string& s) {
  if (s.empty() || !(std::isalpha(static_cast<unsigned char>(s[0])) || s[0] == '_')) return false;
  for (char c : s)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_')) return false;
  return true;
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
  t.row_start.push_back(0);
  for (std::size_t r = 0; r < law.regions.size(); ++r) {
    const CriticalRegion& cr = law.regions[r];
    t.leaf_regions.push_back(static_cast<std::int32_t>(r));
    for (Eigen::Index i = 0; i < cr.H.rows(); ++i) {
      for (Eigen::Index j = 0; j < cr.H.cols(); ++j) t.rows.push_back(cr.H(i, j));
      t.rows.push_back(cr.k(i));
    }
    t.row_start.push_back(t.row_start.back() + static_cast<std::int32_t>(cr.H.rows()));
  }
  t.stats.n_leaves = 1;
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

std::string export_c(const PwaLaw& law, const CExportSettings& settings) {
  if (!is_c_identifier(settings.prefix))
    throw InputError("export: prefix '" + settings.prefix + "' is not a C identifier");
  const BstTree tree =
      settings.locator == Locator::Bst ? build_bst(law, settings.bst) : one_leaf(law);
  const int n = law.nx(), m = law.nu();
  std::vector<double> f0, g0;
  for (const CriticalRegion& r : law.regions) {
    for (int i = 0; i < m; ++i) {
      for (int j = 0; j < n; ++j) f0.push_back(r.F(i, j));
      g0.push_back(r.g(i));
    }
  }
  const std::string P = settings.prefix, PU = upper(settings.prefix);
  return render_template(
      templates::kCLawHeader,
      {{"PREFIX", P},
       {"PREFIX_UPPER", PU},
       {"GUARD", PU + "_LAW_H"},
       {"NAME", comment_safe(law.problem.name)},
       {"LOCATOR", settings.locator == Locator::Bst ? "binary search tree" : "sequential"},
       {"NX", std::to_string(n)},
       {"NU", std::to_string(m)},
       {"N_REGIONS", std::to_string(law.regions.size())},
       {"N_NODES", std::to_string(tree.stats.n_nodes)},
       {"N_LEAVES", std::to_string(tree.stats.n_leaves)},
       {"CONTAINMENT", number(tol::kContainment)},
       {"BAND", number(tree.band)},
       {"ROOT", std::to_string(tree.root)},
       {"ROW_START", table(tree.row_start)},
       {"ROWS", table(tree.rows)},
       {"F0", table(f0)},
       {"G0", table(g0)},
       {"PLANE", table(tree.plane)},
       {"CHILD", table(tree.child)},
       {"LEAF_START", table(tree.leaf_start)},
       {"LEAF_REGIONS", table(tree.leaf_regions)}});
}

}  // namespace plcbc
