#include "mpqp/distributed_cover_check.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cstdint>
#include <cstring>

#include "mpqp/combinatorial_explorer.h"
#include "mpqp/neighbours.h"

namespace plcbc {
namespace {

// "Does the region named `set` hold every point of `points`?"
struct HoldsQuery {
  std::vector<int> set;
  std::vector<Eigen::VectorXd> points;
};

// Answers from the owner: the region holds the points, does not, or the set is no region of it.
enum Answer : std::uint64_t { kNo = 0, kYes = 1, kNoRegion = 2 };

void put_double(std::vector<std::uint64_t>& out, double x) {
  std::uint64_t w;
  std::memcpy(&w, &x, sizeof w);
  out.push_back(w);
}

double get_double(const std::uint64_t* p) {
  double x;
  std::memcpy(&x, p, sizeof x);
  return x;
}

// One round: each query goes to the owner of its set, which answers from its own regions.
std::vector<Answer> ask_owners(const ScaledMpqp& sp, const std::vector<HoldsQuery>& queries,
                               const std::vector<ThetaRegion>& regions, const RegionIndex& index,
                               const RankGroup& group) {
  const int ranks = group.size();
  const std::size_t words = static_cast<std::size_t>((sp.n_rows() + 63) / 64);
  const std::size_t n = static_cast<std::size_t>(sp.n_params());
  // Message per query: the set's words, the number of points, the points.
  std::vector<std::vector<std::uint64_t>> out(static_cast<std::size_t>(ranks));
  std::vector<std::vector<std::size_t>> sent(static_cast<std::size_t>(ranks));  // query ids
  for (std::size_t k = 0; k < queries.size(); ++k) {
    const ActiveSetBits b(sp.n_rows(), queries[k].set);
    const std::size_t to = static_cast<std::size_t>(owner_of(b, ranks));
    out[to].insert(out[to].end(), b.words().begin(), b.words().end());
    out[to].push_back(queries[k].points.size());
    for (const Eigen::VectorXd& x : queries[k].points)
      for (Eigen::Index j = 0; j < x.size(); ++j) put_double(out[to], x[j]);
    sent[to].push_back(k);
  }
  const std::vector<std::vector<std::uint64_t>> in = group.exchange(out);
  std::vector<std::vector<std::uint64_t>> replies(in.size());
  for (std::size_t from = 0; from < in.size(); ++from) {
    const std::vector<std::uint64_t>& msg = in[from];
    for (std::size_t pos = 0; pos < msg.size();) {
      const std::vector<int> set = ActiveSetBits::from_words(msg.data() + pos, words).rows();
      pos += words;
      const std::size_t n_points = static_cast<std::size_t>(msg[pos++]);
      const auto it = index.find(set);
      Answer a = it == index.end() ? kNoRegion : kYes;
      for (std::size_t p = 0; p < n_points; ++p, pos += n) {
        if (a != kYes) continue;
        Eigen::VectorXd x(static_cast<Eigen::Index>(n));
        for (std::size_t j = 0; j < n; ++j) x[static_cast<Eigen::Index>(j)] = get_double(&msg[pos + j]);
        const ThetaRegion& t = regions[it->second];
        if ((t.A * x - t.b).maxCoeff() > sp.tol.containment) a = kNo;
      }
      replies[from].push_back(a);
    }
  }
  const std::vector<std::vector<std::uint64_t>> back = group.exchange(replies);
  std::vector<Answer> answers(queries.size(), kNo);
  for (std::size_t r = 0; r < back.size(); ++r) {
    for (std::size_t i = 0; i < back[r].size() && i < sent[r].size(); ++i)
      answers[sent[r][i]] = static_cast<Answer>(back[r][i]);
  }
  return answers;
}

// check_facets' holds() for a batch: a set that is no region of its owner is classified here
// and, if weakly active, its strong rows are asked for in a second round.
std::vector<char> holds_on_ranks(const ScaledMpqp& sp, const std::vector<HoldsQuery>& queries,
                                 const std::vector<ThetaRegion>& regions,
                                 const RegionIndex& index, const RankGroup& group,
                                 tbb::task_arena& arena) {
  const std::vector<Answer> first = ask_owners(sp, queries, regions, index, group);
  std::vector<char> out(queries.size(), 0);
  std::vector<Candidate> verdicts(queries.size());
  arena.execute([&] {
    tbb::parallel_for(std::size_t{0}, queries.size(), [&](std::size_t k) {
      if (first[k] == kNoRegion) verdicts[k] = classify_candidate(sp, queries[k].set);
    });
  });
  std::vector<HoldsQuery> again;
  std::vector<std::size_t> again_of;
  for (std::size_t k = 0; k < queries.size(); ++k) {
    out[k] = first[k] == kYes;
    if (first[k] == kNoRegion && verdicts[k].kind == CandidateKind::Redirect) {
      again.push_back({verdicts[k].strong, queries[k].points});
      again_of.push_back(k);
    }
  }
  const std::vector<Answer> second = ask_owners(sp, again, regions, index, group);
  for (std::size_t i = 0; i < again.size(); ++i) out[again_of[i]] = second[i] == kYes;
  return out;
}

// Regions checked per round of questions (about 25 facets each, a few hundred bytes a facet).
constexpr std::size_t kRegionsPerBatch = 4096;

// Where one facet's check stands.
struct FacetState {
  std::size_t region;
  Eigen::Index facet;
  Eigen::VectorXd p, q, near;
  QpAt at_p = QpAt::Failure, at_near = QpAt::Failure;
  std::vector<int> set_p, set_near;
  bool done = false;
};

}  // namespace

namespace {

// The check of regions [first, last) into reports (collective: every rank calls it as often).
void check_batch(const ScaledMpqp& sp, const std::vector<ThetaRegion>& regions,
                 const RegionIndex& index, const RankGroup& group, tbb::task_arena& arena,
                 std::size_t first, std::size_t last,
                 std::vector<std::vector<FacetReport>>& reports) {
  std::vector<FacetState> open;  // the facets that are neither box rows nor end at the box
  std::vector<HoldsQuery> guesses;
  for (std::size_t r = first; r < last; ++r) {
    const ThetaRegion& reg = regions[r];
    reports[r].resize(static_cast<std::size_t>(reg.A.rows()));
    for (Eigen::Index f = 0; f < reg.A.rows(); ++f) {
      const RowTag tag = reg.tags[static_cast<std::size_t>(f)];
      if (tag.kind == RowKind::Box) continue;
      Eigen::VectorXd p = step_out_point(reg, static_cast<int>(f), sp.tol);
      if (p.cwiseAbs().maxCoeff() > 1.0) continue;
      const Eigen::VectorXd& q = reg.facet_points[static_cast<std::size_t>(f)];
      std::vector<int> guess = textbook_neighbour(reg, static_cast<int>(f));
      reports[r][static_cast<std::size_t>(f)].kind = FacetCover::Crossed;
      guesses.push_back({std::move(guess), {p, q}});
      FacetState s;
      s.region = r;
      s.facet = f;
      s.p = std::move(p);
      s.q = q;
      s.near = q + sp.tol.min_facet_step * reg.A.row(f).transpose();
      open.push_back(std::move(s));
    }
  }
  // 1. The textbook neighbour holds p and q.
  const std::vector<char> by_guess = holds_on_ranks(sp, guesses, regions, index, group, arena);
  guesses.clear();
  guesses.shrink_to_fit();
  for (std::size_t k = 0; k < open.size(); ++k) open[k].done = by_guess[k];
  // 2. The QP's optimal set at p holds p and q (or the QP is infeasible at p: the border).
  arena.execute([&] {
    tbb::parallel_for(std::size_t{0}, open.size(), [&](std::size_t k) {
      FacetState& s = open[k];
      if (s.done) return;
      s.at_p = active_set_at(sp, s.p, s.set_p);
    });
  });
  std::vector<HoldsQuery> at_p;
  std::vector<std::size_t> at_p_of;
  for (std::size_t k = 0; k < open.size(); ++k) {
    FacetState& s = open[k];
    if (s.done) continue;
    if (s.at_p == QpAt::Infeasible) {
      reports[s.region][static_cast<std::size_t>(s.facet)].kind = FacetCover::Infeasible;
      s.done = true;
    } else if (s.at_p == QpAt::Optimal) {
      at_p.push_back({s.set_p, {s.p, s.q}});
      at_p_of.push_back(k);
    }
  }
  const std::vector<char> by_p = holds_on_ranks(sp, at_p, regions, index, group, arena);
  for (std::size_t i = 0; i < at_p.size(); ++i) {
    FacetState& s = open[at_p_of[i]];
    if (by_p[i]) {
      s.done = true;
    } else {
      reports[s.region][static_cast<std::size_t>(s.facet)].across.push_back(s.set_p);
    }
  }
  // 3. A region thinner than the step may lie between q and p: the set optimal just across q.
  arena.execute([&] {
    tbb::parallel_for(std::size_t{0}, open.size(), [&](std::size_t k) {
      FacetState& s = open[k];
      if (!s.done) s.at_near = active_set_at(sp, s.near, s.set_near);
    });
  });
  std::vector<HoldsQuery> at_near;
  std::vector<std::size_t> at_near_of;
  for (std::size_t k = 0; k < open.size(); ++k) {
    const FacetState& s = open[k];
    if (s.done || s.at_near != QpAt::Optimal) continue;
    at_near.push_back({s.set_near, {s.near}});
    at_near_of.push_back(k);
  }
  const std::vector<char> by_near = holds_on_ranks(sp, at_near, regions, index, group, arena);
  for (std::size_t i = 0; i < at_near.size(); ++i) {
    FacetState& s = open[at_near_of[i]];
    if (by_near[i]) {
      s.done = true;
    } else {
      reports[s.region][static_cast<std::size_t>(s.facet)].across.push_back(s.set_near);
    }
  }
  for (const FacetState& s : open) {
    if (s.done) continue;
    reports[s.region][static_cast<std::size_t>(s.facet)].kind =
        s.at_p == QpAt::Failure && s.at_near != QpAt::Optimal ? FacetCover::QpFailed
                                                               : FacetCover::Uncovered;
  }
}

}  // namespace

std::vector<std::vector<FacetReport>> check_facets_on_ranks(
    const ScaledMpqp& sp, const std::vector<ThetaRegion>& regions, const RegionIndex& index,
    const RankGroup& group, tbb::task_arena& arena) {
  std::vector<std::vector<FacetReport>> reports(regions.size());
  // In batches of regions, so that the facets' points and questions in flight stay bounded;
  // every rank takes as many batches as the rank with the most regions.
  double most = 0;
  for (double n : group.all_values(static_cast<double>(regions.size()))) most = std::max(most, n);
  const std::size_t batches =
      (static_cast<std::size_t>(most) + kRegionsPerBatch - 1) / kRegionsPerBatch;
  for (std::size_t b = 0; b < batches; ++b) {
    const std::size_t first = std::min(regions.size(), b * kRegionsPerBatch);
    const std::size_t last = std::min(regions.size(), first + kRegionsPerBatch);
    check_batch(sp, regions, index, group, arena, first, last, reports);
  }
  return reports;
}

}  // namespace plcbc
