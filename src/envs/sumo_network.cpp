#include "envs/sumo_network.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <map>
#include <set>
#include <sstream>

#include "common/atomic_file.h"
#include "common/errors.h"
#include "envs/run_program.h"

namespace fs = std::filesystem;

namespace plcbc {

namespace {

std::string link_id(int z) { return "L" + std::to_string(z + 1); }

int junction_of_link(const TrafficNetwork& net, int z) {
  return net.junction_of_stage(net.stage_of_link[z]);
}

/// The junctions whose links turn into link z, in junction order.
std::vector<int> feeding_junctions(const TrafficNetwork& net, int z) {
  std::set<int> js;
  for (int w = 0; w < net.n_links(); ++w)
    if (net.split(z, w) > 0) js.insert(junction_of_link(net, w));
  return {js.begin(), js.end()};
}

/// The edge a vehicle at junction j takes into link r (its connector when r has several).
std::string entry_edge_from(const SumoLayout& layout, int r, const std::string& junction) {
  for (const std::string& e : layout.link_edges[static_cast<std::size_t>(r)])
    if (layout.edge(e).from == junction) return e;
  return layout.main_edge(r);
}

/// Lane-to-lane connections from every lane of `from` into lanes [first, first + count) of
/// `to`, spread in lane order (lane i to first + i * count / lanes of `from`).
void connect(SumoLayout& layout, const std::string& from, const std::string& to, int first,
             int count, int junction, int link) {
  const int lanes = layout.edge(from).lanes;
  for (int i = 0; i < lanes; ++i) {
    SumoConnection c{from, to, i, first + i * count / lanes, junction, link, -1};
    if (junction >= 0) c.index = layout.signal_count[static_cast<std::size_t>(junction)]++;
    layout.connections.push_back(c);
  }
}

std::string fmt(double v) {
  std::ostringstream o;
  o.precision(10);
  o << v;
  return o.str();
}

}  // namespace

const SumoEdge& SumoLayout::edge(const std::string& id) const {
  for (const SumoEdge& e : edges)
    if (e.id == id) return e;
  throw std::logic_error("sumo layout: no edge " + id);
}

SumoLayout sumo_layout(const TrafficNetwork& net) {
  SumoLayout layout;
  const int J = net.n_junctions(), L = net.n_links();
  for (int j = 0; j < J; ++j) layout.junctions.push_back(std::string(1, static_cast<char>('A' + j)));
  layout.link_edges.resize(static_cast<std::size_t>(L));
  for (int z = 0; z < L; ++z) {
    const int lanes = static_cast<int>(net.lanes[z]);
    const std::string to = layout.junctions[static_cast<std::size_t>(junction_of_link(net, z))];
    const std::vector<int> feeders = feeding_junctions(net, z);
    std::string from;
    if (feeders.empty()) {
      from = "in" + std::to_string(z + 1);
    } else if (feeders.size() == 1) {
      from = layout.junctions[static_cast<std::size_t>(feeders[0])];
    } else {
      from = "M" + std::to_string(z + 1);
      for (int j : feeders) {
        const std::string& jid = layout.junctions[static_cast<std::size_t>(j)];
        layout.edges.push_back({link_id(z) + "_" + jid, jid, from, lanes, kSumoConnectorLength});
        layout.link_edges[static_cast<std::size_t>(z)].push_back(layout.edges.back().id);
      }
    }
    layout.edges.push_back({link_id(z), from, to, lanes, net.x_max[z] / lanes * kSumoVehicleSpace});
    layout.link_edges[static_cast<std::size_t>(z)].push_back(link_id(z));
  }
  // Exits: a junction some of whose links' outflow turns nowhere.
  const Eigen::VectorXd turning = net.split.colwise().sum().transpose();
  layout.exit_edge.assign(static_cast<std::size_t>(J), "");
  int widest = 1;
  for (int z = 0; z < L; ++z) widest = std::max(widest, static_cast<int>(net.lanes[z]));
  for (int z = 0; z < L; ++z) {
    const int j = junction_of_link(net, z);
    std::string& exit = layout.exit_edge[static_cast<std::size_t>(j)];
    if (turning[z] < 1.0 && exit.empty()) {
      const std::string& jid = layout.junctions[static_cast<std::size_t>(j)];
      exit = "out_" + jid;
      layout.edges.push_back({exit, jid, "sink_" + jid, widest, kSumoExitLength});
    }
  }
  // Connections at the junctions (signalled), then at the merge nodes.
  layout.signal_count.assign(static_cast<std::size_t>(J), 0);
  // Every lane of a link leads to each of its targets (the links it turns into, then the exit):
  // with lanes per direction, a vehicle would have to change lanes on links of 50 to 225 m
  // in queues, and one stuck at a lane's end locks the loop 2 -> 4 -> 6 -> 8 -> 2. Links of one
  // stage that feed the same edge get their own share of its lanes (in link order), so that
  // streams green together do not merge into one lane.
  std::map<std::pair<std::string, int>, std::vector<int>> feeders;  // (edge, stage) -> links
  auto targets_of = [&](int w) {
    const std::string& jid = layout.junctions[static_cast<std::size_t>(junction_of_link(net, w))];
    std::vector<std::string> t;
    for (int r = 0; r < L; ++r)
      if (net.split(r, w) > 0) t.push_back(entry_edge_from(layout, r, jid));
    if (turning[w] < 1.0) t.push_back(layout.exit_edge[static_cast<std::size_t>(junction_of_link(net, w))]);
    return t;
  };
  for (int w = 0; w < L; ++w)
    for (const std::string& t : targets_of(w)) feeders[{t, net.stage_of_link[w]}].push_back(w);
  for (int w = 0; w < L; ++w) {
    for (const std::string& t : targets_of(w)) {
      const std::vector<int>& f = feeders[{t, net.stage_of_link[w]}];
      const int m = static_cast<int>(f.size()), n = layout.edge(t).lanes;
      const int k = static_cast<int>(std::find(f.begin(), f.end(), w) - f.begin());
      const int first = m <= n ? k * n / m : 0, count = m <= n ? (k + 1) * n / m - first : n;
      connect(layout, link_id(w), t, first, count, junction_of_link(net, w), w);
    }
  }
  for (int z = 0; z < L; ++z) {
    const auto& edges = layout.link_edges[static_cast<std::size_t>(z)];
    const int lanes = static_cast<int>(net.lanes[z]);
    for (std::size_t i = 0; i + 1 < edges.size(); ++i) connect(layout, edges[i], edges.back(), 0, lanes, -1, z);
  }
  return layout;
}

std::vector<SumoPhase> sumo_phases(const TrafficNetwork& net, const SumoLayout& layout, int j,
                                   const Eigen::VectorXd& greens) {
  const int n = layout.signal_count[static_cast<std::size_t>(j)];
  const int stages = net.stages_of_junction[static_cast<std::size_t>(j)];
  const double intergreen = net.lost_time[j] / stages;
  std::vector<SumoPhase> phases;
  for (int s = net.first_stage(j); s < net.first_stage(j) + stages; ++s) {
    std::string green(static_cast<std::size_t>(n), 'r'), yellow = green, red = green;
    auto in_stage = [&](const SumoConnection& c) {
      return c.junction == j && net.stage_of_link[c.link] == s;
    };
    std::map<std::pair<std::string, int>, int> into;  // target lane -> connections in the stage
    for (const SumoConnection& c : layout.connections)
      if (in_stage(c)) ++into[{c.to, c.to_lane}];
    for (const SumoConnection& c : layout.connections) {
      if (!in_stage(c)) continue;
      green[static_cast<std::size_t>(c.index)] = into[{c.to, c.to_lane}] > 1 ? 'g' : 'G';
      yellow[static_cast<std::size_t>(c.index)] = 'y';
    }
    const double y = std::min(kSumoYellow, intergreen);
    phases.push_back({greens[s], green});
    phases.push_back({y, yellow});
    if (intergreen > y) phases.push_back({intergreen - y, red});
  }
  return phases;
}

std::vector<SumoRoute> sumo_routes(const TrafficNetwork& net, const SumoLayout& layout, int z) {
  std::vector<SumoRoute> routes;
  const Eigen::VectorXd turning = net.split.colwise().sum().transpose();
  // Depth first: `edges` ends with link w's main edge, reached with probability p.
  std::function<void(int, std::vector<std::string>&, double)> extend =
      [&](int w, std::vector<std::string>& edges, double p) {
        if (p < kSumoRouteCutoff) {
          routes.push_back({edges, p});
          return;
        }
        const int j = junction_of_link(net, w);
        const std::string& jid = layout.junctions[static_cast<std::size_t>(j)];
        if (turning[w] < 1.0) {
          edges.push_back(layout.exit_edge[static_cast<std::size_t>(j)]);
          routes.push_back({edges, p * (1.0 - turning[w])});
          edges.pop_back();
        }
        for (int r = 0; r < net.n_links(); ++r) {
          if (!(net.split(r, w) > 0)) continue;
          const std::size_t size = edges.size();
          const std::string first = entry_edge_from(layout, r, jid);
          edges.push_back(first);
          if (first != layout.main_edge(r)) edges.push_back(layout.main_edge(r));
          const double into = p * net.split(r, w);
          if (net.exit[r] > 0) routes.push_back({edges, into * net.exit[r]});
          extend(r, edges, into * (1.0 - net.exit[r]));
          edges.resize(size);
        }
      };
  std::vector<std::string> start{layout.main_edge(z)};
  extend(z, start, 1.0);
  return routes;
}

std::string sumo_nodes_xml(const TrafficNetwork& net, const SumoLayout& layout) {
  // Junctions on a circle; every other node placed outward of (or between) the junctions it
  // touches. Only the drawing depends on it: edge lengths are given explicitly.
  const int J = net.n_junctions();
  std::vector<std::pair<std::string, Eigen::Vector2d>> nodes;
  auto position = [&](const std::string& id) -> Eigen::Vector2d {
    for (const auto& n : nodes)
      if (n.first == id) return n.second;
    throw std::logic_error("sumo layout: no node " + id);
  };
  for (int j = 0; j < J; ++j) {
    const double a = 2 * M_PI * j / J;
    nodes.push_back({layout.junctions[static_cast<std::size_t>(j)], 400.0 * Eigen::Vector2d(std::cos(a), std::sin(a))});
  }
  int k = 0;
  for (const SumoEdge& e : layout.edges) {
    const bool from_known = std::any_of(nodes.begin(), nodes.end(), [&](auto& n) { return n.first == e.from; });
    const bool to_known = std::any_of(nodes.begin(), nodes.end(), [&](auto& n) { return n.first == e.to; });
    if (from_known && to_known) continue;
    const std::string& known = from_known ? e.from : e.to;
    const std::string& fresh = from_known ? e.to : e.from;
    const Eigen::Vector2d p = position(known);
    const double a = std::atan2(p.y(), p.x()) + 0.35 * (++k % 3 - 1);
    const double r = fresh[0] == 'M' ? -120.0 : 250.0;  // merge nodes inward, fringe outward
    nodes.push_back({fresh, p + r * Eigen::Vector2d(std::cos(a), std::sin(a))});
  }
  std::ostringstream o;
  o << "<nodes>\n";
  for (const auto& [id, p] : nodes) {
    const bool signal = std::find(layout.junctions.begin(), layout.junctions.end(), id) != layout.junctions.end();
    o << "  <node id=\"" << id << "\" x=\"" << fmt(p.x()) << "\" y=\"" << fmt(p.y()) << "\" type=\""
      << (signal ? "traffic_light\" tl=\"" + id : std::string("priority")) << "\"/>\n";
  }
  o << "</nodes>\n";
  return o.str();
}

std::string sumo_edges_xml(const SumoLayout& layout) {
  std::ostringstream o;
  o << "<edges>\n";
  for (const SumoEdge& e : layout.edges)
    o << "  <edge id=\"" << e.id << "\" from=\"" << e.from << "\" to=\"" << e.to << "\" numLanes=\""
      << e.lanes << "\" speed=\"" << kSumoSpeed << "\" length=\"" << fmt(e.length) << "\"/>\n";
  o << "</edges>\n";
  return o.str();
}

std::string sumo_connections_xml(const SumoLayout& layout) {
  std::ostringstream o;
  o << "<connections>\n";
  for (const SumoConnection& c : layout.connections)
    o << "  <connection from=\"" << c.from << "\" to=\"" << c.to << "\" fromLane=\"" << c.from_lane
      << "\" toLane=\"" << c.to_lane << "\"/>\n";
  o << "</connections>\n";
  return o.str();
}

std::string sumo_tls_xml(const TrafficNetwork& net, const SumoLayout& layout) {
  Eigen::VectorXd equal(net.n_stages());
  for (int j = 0; j < net.n_junctions(); ++j) {
    const int n = net.stages_of_junction[static_cast<std::size_t>(j)];
    for (int s = net.first_stage(j); s < net.first_stage(j) + n; ++s)
      equal[s] = (net.cycle - net.lost_time[j]) / n;
  }
  std::ostringstream o;
  o << "<tlLogics>\n";
  for (int j = 0; j < net.n_junctions(); ++j) {
    o << "  <tlLogic id=\"" << layout.junctions[static_cast<std::size_t>(j)]
      << "\" type=\"static\" programID=\"0\" offset=\"0\">\n";
    for (const SumoPhase& p : sumo_phases(net, layout, j, equal))
      o << "    <phase duration=\"" << fmt(p.duration) << "\" state=\"" << p.state << "\"/>\n";
    o << "  </tlLogic>\n";
  }
  for (const SumoConnection& c : layout.connections) {
    if (c.junction < 0) continue;
    o << "  <connection from=\"" << c.from << "\" to=\"" << c.to << "\" fromLane=\"" << c.from_lane
      << "\" toLane=\"" << c.to_lane << "\" tl=\"" << layout.junctions[static_cast<std::size_t>(c.junction)]
      << "\" linkIndex=\"" << c.index << "\"/>\n";
  }
  o << "</tlLogics>\n";
  return o.str();
}

std::string sumo_routes_xml(const TrafficNetwork& net, const SumoLayout& layout) {
  std::ostringstream o;
  // impatience 1: a vehicle that has waited at a minor green accepts smaller gaps (SUMO's
  // junction model), so merging minor streams are not starved.
  o << "<routes>\n  <vType id=\"car\" length=\"5\" minGap=\"2.5\" impatience=\"1\"/>\n";
  for (int z = 0; z < net.n_links(); ++z) {
    int k = 0;
    for (const SumoRoute& r : sumo_routes(net, layout, z)) {
      o << "  <route id=\"" << link_id(z) << "_" << k++ << "\" edges=\"";
      for (std::size_t i = 0; i < r.edges.size(); ++i) o << (i ? " " : "") << r.edges[i];
      o << "\"/>\n";
    }
  }
  o << "</routes>\n";
  return o.str();
}

SumoFiles write_sumo_network(const TrafficNetwork& net, const std::string& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw InputError("traffic-sumo: cannot create " + dir + ": " + ec.message());
  const SumoLayout layout = sumo_layout(net);
  const fs::path d(dir);
  write_file_atomic((d / "network.nod.xml").string(), sumo_nodes_xml(net, layout));
  write_file_atomic((d / "network.edg.xml").string(), sumo_edges_xml(layout));
  write_file_atomic((d / "network.con.xml").string(), sumo_connections_xml(layout));
  write_file_atomic((d / "network.tll.xml").string(), sumo_tls_xml(net, layout));
  SumoFiles f{dir, (d / "network.net.xml").string(), (d / "routes.rou.xml").string()};
  write_file_atomic(f.routes, sumo_routes_xml(net, layout));
  const std::string log = (d / "netconvert.log").string();
  const int rc = run_program(
      {"netconvert", "--node-files", (d / "network.nod.xml").string(), "--edge-files",
       (d / "network.edg.xml").string(), "--connection-files", (d / "network.con.xml").string(),
       "--tllogic-files", (d / "network.tll.xml").string(), "--output-file", f.net,
       "--no-internal-links", "true", "--no-turnarounds", "true", "--offset.disable-normalization",
       "true", "--xml-validation", "never", "--no-warnings", "true"},
      log);
  if (rc != 0) {
    const std::string why = fs::exists(log) ? read_file(log) : "";
    throw InputError("traffic-sumo: netconvert " +
                     (rc < 0 ? std::string("cannot be run (is SUMO installed? scripts/setup.sh)")
                             : "failed:" + first_lines(why, 6)));
  }
  return f;
}

}  // namespace plcbc
