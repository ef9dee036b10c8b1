// Construction of the point-location tree (see bst.h for the search rule it must satisfy).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>

#include "common/tolerances.h"
#include "mpqp/lp.h"
#include "pwa/bst.h"

namespace plcbc {

namespace {

// A split that fails to shrink the larger child is retried with the next best hyperplanes.
constexpr int kSplitRetries = 4;

constexpr double kInf = std::numeric_limits<double>::infinity();

// What the builder knows about one region (enlarged by tol::kContainment, as locate sees it).
struct RegionGeometry {
  Eigen::VectorXd box_lo, box_hi;  // outer bound
  Eigen::MatrixXd inner;           // columns: points inside (Chebyshev centre, LP vertices)
  double radius = -1.0;            // ball around inner.col(0) inside the region; < 0: none
  std::unique_ptr<lp::PolytopeLp> lp;
};

struct Sides {
  bool left = false, right = false;
};

class Builder {
 public:
  Builder(const PwaLaw& law, const BstSettings& s, BstTree& t)
      : law_(law), s_(s), t_(t), n_(law.nx()), half_band_(0.5 * s.band) {}

  void run() {
    for (std::size_t r = 0; r < law_.regions.size(); ++r) geometry_.push_back(measure(r));
    index_planes();
    std::vector<int> all(law_.regions.size());
    for (std::size_t r = 0; r < all.size(); ++r) all[r] = static_cast<int>(r);
    t_.root = build(all, 0);
  }

 private:
  RegionGeometry measure(std::size_t r) {
    const CriticalRegion& cr = law_.regions[r];
    RegionGeometry g;
    g.box_lo = Eigen::VectorXd::Constant(n_, -kInf);
    g.box_hi = Eigen::VectorXd::Constant(n_, kInf);
    std::vector<Eigen::VectorXd> pts;
    // The stored Chebyshev data are not trusted: the ball used is the centre's own distance to
    // the nearest (enlarged) hyperplane, and a centre outside the region is not used at all.
    g.radius = -1.0;
    if (cr.chebyshev_center.size() == n_ && cr.chebyshev_center.allFinite()) {
      double slack = kInf;
      for (Eigen::Index i = 0; i < cr.H.rows(); ++i) {
        const double norm = cr.H.row(i).norm();
        if (norm > tol::kZero)
          slack = std::min(
              slack, (cr.k(i) + tol::kContainment - cr.H.row(i).dot(cr.chebyshev_center)) / norm);
      }
      if (slack >= 0.0 && slack < kInf) {
        pts.push_back(cr.chebyshev_center);
        g.radius = slack;
      }
    }
    if (cr.H.rows() > 0) {
      const Eigen::VectorXd k = cr.k.array() + tol::kContainment;
      g.lp = std::make_unique<lp::PolytopeLp>(cr.H, k);
      for (int j = 0; j < n_; ++j) {
        for (double sign : {1.0, -1.0}) {
          const lp::LpResult res = g.lp->maximise(sign * Eigen::VectorXd::Unit(n_, j));
          ++t_.stats.n_lps;
          if (res.status != lp::LpStatus::Optimal) continue;
          const double v = sign * res.objective;
          const double slack = tol::kBstBoxSlack * (1.0 + std::abs(v));
          if (sign > 0)
            g.box_hi(j) = v + slack;
          else
            g.box_lo(j) = v - slack;
          pts.push_back(res.x);
        }
      }
    }
    g.inner.resize(n_, static_cast<Eigen::Index>(pts.size()));
    for (std::size_t i = 0; i < pts.size(); ++i) g.inner.col(static_cast<Eigen::Index>(i)) = pts[i];
    return g;
  }

  // Sides that the inner points (and the inscribed ball) prove the region reaches.
  Sides proven(int r, const Eigen::VectorXd& a, double b) const {
    const RegionGeometry& g = geometry_[static_cast<std::size_t>(r)];
    // min / max of s = a'p - b over the inner points p, without temporaries (hot loop).
    double lo = kInf, hi = -kInf;
    for (Eigen::Index c = 0; c < g.inner.cols(); ++c) {
      const double s = a.dot(g.inner.col(c)) - b;
      lo = std::min(lo, s);
      hi = std::max(hi, s);
    }
    if (g.radius > 0.0) {  // the ball around column 0 (a has unit norm)
      const double s0 = a.dot(g.inner.col(0)) - b;
      lo = std::min(lo, s0 - g.radius);
      hi = std::max(hi, s0 + g.radius);
    }
    Sides out;
    out.left = lo < -half_band_;
    out.right = hi > half_band_;
    return out;
  }

  // Optimistic sides (inner points only), used to score hyperplanes cheaply.
  Sides guess(int r, const Eigen::VectorXd& a, double b) const {
    Sides out = proven(r, a, b);
    if (!out.left && !out.right) out.left = out.right = true;
    return out;
  }

  // The exact sides: does the region reach s < -band/2 (left), s > band/2 (right)? A region
  // inside the slab goes to both (the slab searches both anyway, so either would do).
  Sides exact(int r, const Eigen::VectorXd& a, double b) {
    const RegionGeometry& g = geometry_[static_cast<std::size_t>(r)];
    const Sides inner = proven(r, a, b);
    double box_min = -b, box_max = -b;
    for (int j = 0; j < n_; ++j) {
      if (a(j) == 0.0) continue;  // avoids 0 * inf
      box_min += std::min(a(j) * g.box_lo(j), a(j) * g.box_hi(j));
      box_max += std::max(a(j) * g.box_lo(j), a(j) * g.box_hi(j));
    }
    Sides out;
    out.left = reaches(g, inner.left, box_min >= -half_band_, -a, b, -1.0);
    out.right = reaches(g, inner.right, box_max <= half_band_, a, b, 1.0);
    if (!out.left && !out.right) out.left = out.right = true;
    return out;
  }

  // Whether the region reaches beyond band/2 on one side: `sure` (an inner point does),
  // `never` (the outer box does not), else one LP maximising d'x (d = +-a).
  bool reaches(const RegionGeometry& g, bool sure, bool never, const Eigen::VectorXd& d, double b,
               double sign) {
    if (sure) return true;
    if (never) return false;
    if (!g.lp) return true;
    const lp::LpResult res = g.lp->maximise(d);
    ++t_.stats.n_lps;
    if (res.status != lp::LpStatus::Optimal) return true;  // unknown: keep it (safe)
    const double extreme = sign * res.objective - b;       // max or min of a'x - b
    return sign > 0 ? extreme > half_band_ : extreme < -half_band_;
  }

  // Every distinct facet hyperplane of the law, once: unit normal, sign-normalised (first
  // non-zero component positive), as a column (a; b) of planes_; region_planes_[r] lists the
  // columns of region r's rows.
  void index_planes() {
    std::vector<std::pair<std::vector<double>, std::pair<int, int>>> rows;  // (a; b), (r, i)
    region_planes_.assign(law_.regions.size(), {});
    for (std::size_t r = 0; r < law_.regions.size(); ++r) {
      const CriticalRegion& cr = law_.regions[r];
      for (Eigen::Index i = 0; i < cr.H.rows(); ++i) {
        const double norm = cr.H.row(i).norm();
        if (norm <= tol::kZero) continue;  // zero row: no hyperplane
        std::vector<double> p(static_cast<std::size_t>(n_) + 1);
        for (int j = 0; j < n_; ++j) p[static_cast<std::size_t>(j)] = cr.H(i, j) / norm;
        p[static_cast<std::size_t>(n_)] = cr.k(i) / norm;
        std::size_t lead = 0;
        while (std::abs(p[lead]) <= tol::kZero) ++lead;
        if (p[lead] < 0)
          for (double& v : p) v = -v;
        rows.push_back({std::move(p), {static_cast<int>(r), static_cast<int>(i)}});
      }
    }
    std::sort(rows.begin(), rows.end());
    std::vector<std::vector<double>> unique;
    for (const auto& row : rows) {
      bool same = !unique.empty();
      for (std::size_t j = 0; same && j < row.first.size(); ++j)
        same = std::abs(row.first[j] - unique.back()[j]) <= tol::kSamePlane;
      if (!same) unique.push_back(row.first);
      region_planes_[static_cast<std::size_t>(row.second.first)].push_back(
          static_cast<int>(unique.size()) - 1);
    }
    planes_.resize(n_ + 1, static_cast<Eigen::Index>(unique.size()));
    for (std::size_t c = 0; c < unique.size(); ++c)
      for (int j = 0; j <= n_; ++j)
        planes_(j, static_cast<Eigen::Index>(c)) = unique[c][static_cast<std::size_t>(j)];
  }

  // The distinct facet hyperplanes of the candidates, an even stride of them (column ids).
  std::vector<int> split_candidates(const std::vector<int>& cand) const {
    std::vector<int> ids;
    for (int r : cand) {
      const auto& own = region_planes_[static_cast<std::size_t>(r)];
      ids.insert(ids.end(), own.begin(), own.end());
    }
    std::sort(ids.begin(), ids.end());
    ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
    const std::size_t want = static_cast<std::size_t>(std::max(1, s_.split_candidates));
    if (ids.size() <= want) return ids;
    std::vector<int> out;
    for (std::size_t i = 0; i < want; ++i) out.push_back(ids[i * ids.size() / want]);
    return out;
  }

  std::int32_t make_leaf(const std::vector<int>& cand, int depth) {
    const auto id = static_cast<std::int32_t>(t_.leaf_start.size() - 1);
    t_.leaf_regions.insert(t_.leaf_regions.end(), cand.begin(), cand.end());
    t_.leaf_start.push_back(static_cast<std::int32_t>(t_.leaf_regions.size()));
    t_.stats.depth = std::max(t_.stats.depth, depth);
    return -(id + 1);
  }

  std::int32_t build(const std::vector<int>& cand, int depth) {
    if (static_cast<int>(cand.size()) <= s_.leaf_size || depth >= t_.max_depth ||
        t_.child.size() / 2 >= s_.max_nodes)
      return make_leaf(cand, depth);
    // Score every sampled hyperplane by the larger child it would give (optimistic guess).
    const std::vector<int> planes = split_candidates(cand);
    std::vector<std::pair<std::pair<int, int>, int>> scored;
    for (int p : planes) {
      const Eigen::VectorXd a = planes_.col(p).head(n_);
      const double b = planes_(n_, p);
      int nl = 0, nr = 0;
      for (int r : cand) {
        const Sides sd = guess(r, a, b);
        nl += sd.left;
        nr += sd.right;
      }
      scored.push_back({{std::max(nl, nr), nl + nr}, p});
    }
    std::sort(scored.begin(), scored.end());
    for (int attempt = 0; attempt < kSplitRetries && attempt < static_cast<int>(scored.size());
         ++attempt) {
      if (scored[static_cast<std::size_t>(attempt)].first.first >= static_cast<int>(cand.size()))
        break;  // even the guess does not shrink the larger side
      const Eigen::VectorXd p = planes_.col(scored[static_cast<std::size_t>(attempt)].second);
      const Eigen::VectorXd a = p.head(n_);
      const double b = p(n_);
      std::vector<int> lc, rc;
      for (int r : cand) {
        const Sides sd = exact(r, a, b);
        if (sd.left) lc.push_back(r);
        if (sd.right) rc.push_back(r);
      }
      if (std::max(lc.size(), rc.size()) >= cand.size()) continue;
      const auto node = static_cast<std::int32_t>(t_.child.size() / 2);
      t_.plane.insert(t_.plane.end(), p.data(), p.data() + p.size());
      t_.child.push_back(0);
      t_.child.push_back(0);
      const std::int32_t l = build(lc, depth + 1);
      const std::int32_t rr = build(rc, depth + 1);
      t_.child[2 * static_cast<std::size_t>(node)] = l;
      t_.child[2 * static_cast<std::size_t>(node) + 1] = rr;
      return node;
    }
    return make_leaf(cand, depth);
  }

  const PwaLaw& law_;
  BstSettings s_;
  BstTree& t_;
  int n_;
  double half_band_;
  std::vector<RegionGeometry> geometry_;
  Eigen::MatrixXd planes_;                       // (n + 1) x distinct hyperplanes
  std::vector<std::vector<int>> region_planes_;  // per region: its columns of planes_
};

}  // namespace

BstTree build_bst(const PwaLaw& law, const BstSettings& settings) {
  if (settings.max_depth < 0 || settings.max_depth > 63)
    throw std::invalid_argument("BstSettings::max_depth must be in [0, 63]");
  if (!(settings.band > 0.0)) throw std::invalid_argument("BstSettings::band must be > 0");
  const auto start = std::chrono::steady_clock::now();
  BstTree t;
  t.nx = law.nx();
  t.band = settings.band;
  t.max_depth = settings.max_depth;
  t.row_start.push_back(0);
  for (const CriticalRegion& cr : law.regions) {
    for (Eigen::Index i = 0; i < cr.H.rows(); ++i) {
      for (int j = 0; j < t.nx; ++j) t.rows.push_back(cr.H(i, j));
      t.rows.push_back(cr.k(i));
    }
    t.row_start.push_back(t.row_start.back() + static_cast<std::int32_t>(cr.H.rows()));
  }
  t.leaf_start.push_back(0);
  Builder(law, settings, t).run();
  BstStats& st = t.stats;
  st.n_nodes = t.child.size() / 2;
  st.n_leaves = t.leaf_start.size() - 1;
  st.leaf_entries = t.leaf_regions.size();
  for (std::size_t l = 0; l < st.n_leaves; ++l)
    st.max_leaf_size = std::max<std::size_t>(
        st.max_leaf_size, static_cast<std::size_t>(t.leaf_start[l + 1] - t.leaf_start[l]));
  st.mean_leaf_size = st.n_leaves ? static_cast<double>(st.leaf_entries) / st.n_leaves : 0.0;
  st.build_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return t;
}

}  // namespace plcbc
