// The SUMO network written from the store-and-forward tables (envs/sumo_network.h), checked in
// netconvert's output and in the route sets.
#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <regex>
#include <unistd.h>

#include "common/atomic_file.h"
#include "envs/sumo_network.h"

namespace plcbc {
namespace {

namespace fs = std::filesystem;

// netconvert's output exists only in a build with SUMO; the layout and routes below are checked
// in every build.
#ifdef PLCBC_WITH_SUMO
/// One generated network per test binary (netconvert takes a fraction of a second).
const std::string& generated_net() {
  static const std::string text = [] {
    const fs::path dir = fs::temp_directory_path() / ("plcbc_sumo_test_" + std::to_string(::getpid()));
    const SumoFiles f = write_sumo_network(five_junction_network(), dir.string());
    std::string t = read_file(f.net);
    fs::remove_all(dir);
    return t;
  }();
  return text;
}

TEST(SumoNetwork, LanesAndLengthsFollowTheLinkTable) {
  // links_table.txt, column 3 (lanes), and the length rule x_max / lanes * 7.5 m.
  const int lanes[11] = {2, 3, 2, 3, 2, 3, 2, 3, 2, 2, 2};
  const TrafficNetwork& net = five_junction_network();
  const std::string& text = generated_net();
  for (int z = 0; z < 11; ++z) {
    const std::string id = "L" + std::to_string(z + 1);
    const std::regex lane_re("<lane id=\"" + id + "_([0-9]+)\"[^>]*length=\"([0-9.]+)\"");
    int count = 0;
    for (auto it = std::sregex_iterator(text.begin(), text.end(), lane_re); it != std::sregex_iterator(); ++it) {
      ++count;
      EXPECT_NEAR(std::stod((*it)[2]), net.x_max[z] / lanes[z] * 7.5, 0.01) << id;
    }
    EXPECT_EQ(count, lanes[z]) << id;
  }
}

TEST(SumoNetwork, EachProgrammeFillsTheCycleWithItsLostTimeAndMinimumGreens) {
  // general.txt: C = 100 s; junctions_table.txt: L_j = 20 s, g_min = 5 s.
  const TrafficNetwork& net = five_junction_network();
  const SumoLayout layout = sumo_layout(net);
  const std::string& text = generated_net();
  const std::regex logic_re("<tlLogic id=\"([A-E])\"[^>]*>([\\s\\S]*?)</tlLogic>");
  const std::regex phase_re("<phase duration=\"([0-9.]+)\"\\s+state=\"([GgyrR]+)\"");
  int logics = 0;
  for (auto it = std::sregex_iterator(text.begin(), text.end(), logic_re); it != std::sregex_iterator(); ++it) {
    ++logics;
    const std::string body = (*it)[2];
    double total = 0, green = 0;
    for (auto p = std::sregex_iterator(body.begin(), body.end(), phase_re); p != std::sregex_iterator(); ++p) {
      const double d = std::stod((*p)[1]);
      const std::string state = (*p)[2];
      total += d;
      if (state.find_first_of("Gg") != std::string::npos) {
        green += d;
        EXPECT_GE(d, 5.0);
      }
    }
    EXPECT_NEAR(total, 100.0, 1e-9) << (*it)[1];
    EXPECT_NEAR(total - green, 20.0, 1e-9) << (*it)[1];
  }
  EXPECT_EQ(logics, 5);
  // Any admissible split: junction A at g = (5, 75) and (75, 5).
  for (double g1 : {5.0, 75.0}) {
    Eigen::VectorXd g = Eigen::VectorXd::Constant(9, 40.0);
    g[0] = g1;
    g[1] = 80.0 - g1;
    double total = 0;
    const std::vector<SumoPhase> phases = sumo_phases(net, layout, 0, g);
    for (const SumoPhase& p : phases) total += p.duration;
    EXPECT_NEAR(total, 100.0, 1e-12);
    EXPECT_EQ(phases.front().duration, g1);
  }
}

#endif  // PLCBC_WITH_SUMO

TEST(SumoNetwork, EveryLinkIsGreenInItsOwnStageOnly) {
  const TrafficNetwork& net = five_junction_network();
  const SumoLayout layout = sumo_layout(net);
  Eigen::VectorXd g = Eigen::VectorXd::Constant(9, 40.0);
  g[2] = 80.0;
  for (int j = 0; j < net.n_junctions(); ++j) {
    const std::vector<SumoPhase> phases = sumo_phases(net, layout, j, g);
    for (const SumoConnection& c : layout.connections) {
      if (c.junction != j) continue;
      // The green phases are every third (two-stage junctions: green, yellow, red per stage).
      for (int k = 0; k < net.stages_of_junction[static_cast<std::size_t>(j)]; ++k) {
        const char shown = phases[static_cast<std::size_t>(3 * k)].state[static_cast<std::size_t>(c.index)];
        const bool own = net.stage_of_link[c.link] == net.first_stage(j) + k;
        EXPECT_EQ(shown == 'G' || shown == 'g', own) << c.from << " -> " << c.to;
      }
    }
  }
}

TEST(SumoNetwork, RoutesReproduceTheTurningRates) {
  // turning_rates_table.txt: vehicles leaving link w turn into r with split(r, w) and leave at
  // the junction with 1 - sum_r split(r, w); of those turning into r, exit(r) leave inside r.
  const TrafficNetwork& net = five_junction_network();
  const SumoLayout layout = sumo_layout(net);
  const int L = net.n_links();
  auto link_of = [&](const std::string& edge) {
    for (int z = 0; z < L; ++z)
      if (layout.main_edge(z) == edge) return z;
    return -1;
  };
  for (int start = 0; start < L; ++start) {
    const std::vector<SumoRoute> routes = sumo_routes(net, layout, start);
    double mass = 0;
    Eigen::MatrixXd turns = Eigen::MatrixXd::Zero(L, L);  // (r, w): expected turns w -> r
    Eigen::VectorXd leave_end = Eigen::VectorXd::Zero(L), to_exit = leave_end, ended = leave_end,
                    entered = leave_end;
    for (const SumoRoute& r : routes) {
      mass += r.probability;
      int prev = -1;
      for (std::size_t i = 0; i < r.edges.size(); ++i) {
        const int z = link_of(r.edges[i]);
        if (z < 0) {
          if (r.edges[i].rfind("out_", 0) == 0) to_exit[prev] += r.probability, leave_end[prev] += r.probability;
          continue;
        }
        if (prev >= 0) turns(z, prev) += r.probability, leave_end[prev] += r.probability, entered[z] += r.probability;
        if (i + 1 == r.edges.size() && prev >= 0) ended[z] += r.probability;
        prev = z;
      }
    }
    EXPECT_NEAR(mass, 1.0, 1e-12) << "routes of link " << start + 1;
    for (int w = 0; w < L; ++w) {
      if (leave_end[w] < 1e-2) continue;  // rarely reached: shares dominated by the cut-off
      for (int r = 0; r < L; ++r)
        EXPECT_NEAR(turns(r, w) / leave_end[w], net.split(r, w), 2e-3) << w + 1 << " -> " << r + 1;
      EXPECT_NEAR(to_exit[w] / leave_end[w], 1.0 - net.split.col(w).sum(), 2e-3) << w + 1;
    }
    for (int r = 0; r < L; ++r)
      if (entered[r] > 1e-2) EXPECT_NEAR(ended[r] / entered[r], net.exit[r], 2e-3) << r + 1;
  }
}

TEST(SumoNetwork, LinkSixIsFedFromBothJunctionsThroughConnectors) {
  // Link 6 receives from link 3 (junction B) and link 4 (junction C).
  const SumoLayout layout = sumo_layout(five_junction_network());
  const std::vector<std::string> expected = {"L6_B", "L6_C", "L6"};
  EXPECT_EQ(layout.link_edges[5], expected);
  EXPECT_EQ(layout.edge("L4").from, "A");
  EXPECT_EQ(layout.edge("L4").to, "C");
  EXPECT_EQ(layout.edge("L1").from, "in1");
  EXPECT_EQ(layout.exit_edge[1], "");  // junction B: link 3 turns wholly (0.7 + 0.3)
}

}  // namespace
}  // namespace plcbc
