#include "mpqp/distributed_cover_check.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <optional>

#include "mpqp/combinatorial_explorer.h"
#include "mpqp/neighbours.h"

namespace plcbc {
namespace {

void put_double(std::vector<std::uint64_t>& out, double x) {
  std::uint64_t w;
  std::memcpy(&w, &x, sizeof w);
  out.push_back(w);
}

double get_double(std::uint64_t w) {
  double x;
  std::memcpy(&x, &w, sizeof x);
  return x;
}

// An owner's answer to a PartQuestion: the part, or "the set is no region of mine".
struct Reply {
  bool no_region = true;
  SegmentPart part;
};

// One round: each question goes to the owner of its set, which answers from its own regions.
// Message per question: the set's words, then a and b; per answer: no_region, lo, hi.
std::vector<Reply> ask_owners(const ScaledMpqp& sp, const std::vector<const PartQuestion*>& qs,
                              const std::vector<ThetaRegion>& regions, const RegionIndex& index,
                              const RankGroup& group) {
  const int ranks = group.size();
  const std::size_t words = static_cast<std::size_t>((sp.n_rows() + 63) / 64);
  const Eigen::Index n = sp.n_params();
  std::vector<std::vector<std::uint64_t>> out(static_cast<std::size_t>(ranks));
  std::vector<std::vector<std::size_t>> sent(static_cast<std::size_t>(ranks));  // question ids
  for (std::size_t k = 0; k < qs.size(); ++k) {
    const ActiveSetBits bits(sp.n_rows(), qs[k]->set);
    const std::size_t to = static_cast<std::size_t>(owner_of(bits, ranks));
    out[to].insert(out[to].end(), bits.words().begin(), bits.words().end());
    for (Eigen::Index j = 0; j < n; ++j) put_double(out[to], qs[k]->a[j]);
    for (Eigen::Index j = 0; j < n; ++j) put_double(out[to], qs[k]->b[j]);
    sent[to].push_back(k);
  }
  const std::vector<std::vector<std::uint64_t>> in = group.exchange(out);
  out.clear();
  const std::size_t per_question = words + 2 * static_cast<std::size_t>(n);
  std::vector<std::vector<std::uint64_t>> replies(in.size());
  for (std::size_t from = 0; from < in.size(); ++from) {
    const std::vector<std::uint64_t>& msg = in[from];
    for (std::size_t pos = 0; pos + per_question <= msg.size(); pos += per_question) {
      const auto it = index.find(ActiveSetBits::from_words(msg.data() + pos, words).rows());
      SegmentPart part;
      if (it != index.end()) {
        Eigen::VectorXd a(n), b(n);
        for (Eigen::Index j = 0; j < n; ++j) {
          a[j] = get_double(msg[pos + words + static_cast<std::size_t>(j)]);
          b[j] = get_double(msg[pos + words + static_cast<std::size_t>(n + j)]);
        }
        part = segment_part(regions[it->second], a, b, sp.tol.containment);
      }
      replies[from].push_back(it == index.end());
      put_double(replies[from], part.lo);
      put_double(replies[from], part.hi);
    }
  }
  const std::vector<std::vector<std::uint64_t>> back = group.exchange(replies);
  std::vector<Reply> answers(qs.size());
  for (std::size_t r = 0; r < back.size(); ++r) {
    for (std::size_t i = 0; i < sent[r].size() && 3 * i + 2 < back[r].size(); ++i) {
      Reply& a = answers[sent[r][i]];
      a.no_region = back[r][3 * i] != 0;
      a.part = SegmentPart{get_double(back[r][3 * i + 1]), get_double(back[r][3 * i + 2])};
    }
  }
  return answers;
}

// The answers check_facets' region_of gives, from the owners: a set that is no region of its
// owner is classified here and, if weakly active, its strong rows are asked for in a second
// round (every rank makes both rounds).
std::vector<std::optional<SegmentPart>> parts_on_ranks(const ScaledMpqp& sp,
                                                       const std::vector<const PartQuestion*>& qs,
                                                       const std::vector<ThetaRegion>& regions,
                                                       const RegionIndex& index,
                                                       const RankGroup& group,
                                                       tbb::task_arena& arena) {
  const std::vector<Reply> first = ask_owners(sp, qs, regions, index, group);
  std::vector<Candidate> verdicts(qs.size());
  arena.execute([&] {
    tbb::parallel_for(std::size_t{0}, qs.size(), [&](std::size_t k) {
      if (first[k].no_region) verdicts[k] = classify_candidate(sp, qs[k]->set);
    });
  });
  std::vector<std::optional<SegmentPart>> out(qs.size());
  std::vector<PartQuestion> strong;
  std::vector<std::size_t> strong_of;
  for (std::size_t k = 0; k < qs.size(); ++k) {
    if (!first[k].no_region) {
      out[k] = first[k].part;
    } else if (verdicts[k].kind == CandidateKind::Redirect) {
      strong.push_back({verdicts[k].strong, qs[k]->a, qs[k]->b});
      strong_of.push_back(k);
    }
  }
  std::vector<const PartQuestion*> again;
  for (const PartQuestion& q : strong) again.push_back(&q);
  const std::vector<Reply> second = ask_owners(sp, again, regions, index, group);
  for (std::size_t i = 0; i < again.size(); ++i) {
    if (!second[i].no_region) out[strong_of[i]] = second[i].part;
  }
  return out;
}

// Regions checked per batch (about 25 facets each, a few hundred bytes a facet).
constexpr std::size_t kRegionsPerBatch = 4096;

// The check of regions [first, last) into reports (collective: every rank calls it as often,
// and asks as many rounds as the rank with the most rounds).
void check_batch(const ScaledMpqp& sp, const std::vector<ThetaRegion>& regions,
                 const RegionIndex& index, const RankGroup& group, tbb::task_arena& arena,
                 std::size_t first, std::size_t last,
                 std::vector<std::vector<FacetReport>>& reports) {
  std::vector<std::vector<FacetCheck>> checks(last - first);
  arena.execute([&] {
    tbb::parallel_for(first, last, [&](std::size_t r) {
      std::vector<FacetCheck>& mine = checks[r - first];
      mine.reserve(static_cast<std::size_t>(regions[r].A.rows()));
      for (Eigen::Index f = 0; f < regions[r].A.rows(); ++f) mine.emplace_back(sp, regions[r], f);
    });
  });
  std::vector<FacetCheck*> open;
  for (std::vector<FacetCheck>& list : checks) {
    for (FacetCheck& c : list)
      if (c.question()) open.push_back(&c);
  }
  while (group.any(!open.empty())) {
    std::vector<const PartQuestion*> qs;
    qs.reserve(open.size());
    for (const FacetCheck* c : open) qs.push_back(c->question());
    const std::vector<std::optional<SegmentPart>> parts =
        parts_on_ranks(sp, qs, regions, index, group, arena);
    arena.execute([&] {
      tbb::parallel_for(std::size_t{0}, open.size(),
                        [&](std::size_t k) { open[k]->answer(sp, parts[k]); });
    });
    open.erase(std::remove_if(open.begin(), open.end(),
                              [](const FacetCheck* c) { return c->question() == nullptr; }),
               open.end());
  }
  for (std::size_t r = first; r < last; ++r) {
    reports[r].clear();
    for (const FacetCheck& c : checks[r - first]) reports[r].push_back(c.report());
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
