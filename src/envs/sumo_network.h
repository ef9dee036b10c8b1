#pragma once
// The store-and-forward network (traffic_network.h) written as a SUMO network: plain-XML nodes,
// edges, connections and traffic-light programmes, netconvert's .net.xml, and a routes file
// whose route choices reproduce the turning rates. Everything is derived from TrafficNetwork;
// nothing of the SUMO network is kept by hand.
#include <Eigen/Dense>
#include <string>
#include <vector>

#include "envs/traffic_network.h"

namespace plcbc {

/// Space one queued vehicle takes in a lane: SUMO's default passenger car, 5 m long with a
/// 2.5 m gap. A link of capacity x_max on n lanes is x_max / n * 7.5 m long, so a full link
/// holds its capacity.
inline constexpr double kSumoVehicleSpace = 7.5;
/// Yellow at the end of every stage, s; the rest of the stage's share of the lost time is red
/// for all.
inline constexpr double kSumoYellow = 3.0;
/// Length of the edges that are not links of the table: the connectors of a link fed from two
/// junctions and the exits of the junctions, m.
inline constexpr double kSumoConnectorLength = 10.0;
inline constexpr double kSumoExitLength = 100.0;
/// Speed limit of every edge (50 km/h), m/s.
inline constexpr double kSumoSpeed = 13.89;
/// A route is ended inside its current link (the vehicle leaves the network there) once its
/// probability falls below this: the turning rates loop (links 2 -> 4 -> 6 -> 8 -> 2), so the
/// routes would otherwise be endless.
inline constexpr double kSumoRouteCutoff = 1e-4;

struct SumoEdge {
  std::string id, from, to;
  int lanes = 1;
  double length = 0;
};

/// A lane-to-lane connection. junction: the junction (0-based) whose signal controls it, -1 at
/// an unsignalled node; link: the link whose stage gives it right of way; index: its position
/// in the junction's signal state string.
struct SumoConnection {
  std::string from, to;
  int from_lane = 0, to_lane = 0;
  int junction = -1, link = -1, index = -1;
};

/// One phase of a signal programme: duration (s) and SUMO state string (one character per
/// connection of the junction: G green with right of way, g green giving way, y yellow, r red).
/// A stage's streams have right of way (G), except lanes that merge into one lane in the same
/// stage: those are minor (g) and follow netconvert's right-of-way between them (two majors
/// would collide; SUMO lets a minor green approach slowly, so only merging streams are minor,
/// and sumo_layout gives links of one stage separate lanes where the target has enough).
struct SumoPhase {
  double duration = 0;
  std::string state;
};

/// The SUMO layout of a network. Junction j is node "A", "B", ... Link z is edge "L<z+1>" into
/// its junction (the one of its stage), starting at the junction that feeds it (the turning
/// rates name it), at a node "in<z+1>" when no link feeds it, or at a node "M<z+1>" reached by
/// one connector edge "L<z+1>_<junction>" from each junction when several feed it (link 6, fed
/// from B and C). The vehicles of a link are those on its edges. The share of a link's outflow
/// that turns nowhere leaves by its junction's exit edge "out_<junction>".
struct SumoLayout {
  std::vector<std::string> junctions;
  std::vector<SumoEdge> edges;
  std::vector<std::vector<std::string>> link_edges;  // per link; its main edge last
  std::vector<std::string> exit_edge;                // per junction; "" when nothing leaves
  std::vector<SumoConnection> connections;
  std::vector<int> signal_count;  // connections per junction (length of its state string)

  const std::string& main_edge(int link) const {
    return link_edges[static_cast<std::size_t>(link)].back();
  }
  const SumoEdge& edge(const std::string& id) const;
};

SumoLayout sumo_layout(const TrafficNetwork& net);

/// One cycle of junction j for the stage greens g (all stages, s): per stage, its green, then
/// kSumoYellow of yellow, then red for all until the stage's share L_j / stages of the lost
/// time is used. The durations sum to the cycle when g does (sum of j's greens = C - L_j).
std::vector<SumoPhase> sumo_phases(const TrafficNetwork& net, const SumoLayout& layout, int j,
                                   const Eigen::VectorXd& greens);

/// A route (edge ids) and its probability among the routes of vehicles starting on its first
/// link.
struct SumoRoute {
  std::vector<std::string> edges;
  double probability = 0;
};

/// The routes of a vehicle on link z: at the end of each link w it turns into link r with
/// probability split(r, w) and leaves by the junction's exit with 1 - sum_r split(r, w); a
/// vehicle turning into r leaves inside r (its route ends there) with probability exit(r).
/// Routes below kSumoRouteCutoff end in their current link. Probabilities sum to 1.
std::vector<SumoRoute> sumo_routes(const TrafficNetwork& net, const SumoLayout& layout, int z);

/// The plain-XML inputs of netconvert and the routes file, as text.
std::string sumo_nodes_xml(const TrafficNetwork& net, const SumoLayout& layout);
std::string sumo_edges_xml(const SumoLayout& layout);
std::string sumo_connections_xml(const SumoLayout& layout);
/// The fixed programme of the equal split (the env sets each cycle's own).
std::string sumo_tls_xml(const TrafficNetwork& net, const SumoLayout& layout);
/// The routes of every link (sumo_routes), route k of link z as "L<z+1>_<k>", and the vehicle
/// type "car". The env picks each vehicle's route by its probability and draws the arrivals
/// at the entries itself (sumo_env.h).
std::string sumo_routes_xml(const TrafficNetwork& net, const SumoLayout& layout);

/// Where a generated network is.
struct SumoFiles {
  std::string dir, net, routes;
};

/// Writes the plain files and the routes into `dir` (created if missing) and runs netconvert
/// there. InputError naming netconvert's first lines when it fails or cannot be run.
SumoFiles write_sumo_network(const TrafficNetwork& net, const std::string& dir);

}  // namespace plcbc
