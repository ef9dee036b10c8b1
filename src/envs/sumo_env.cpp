#include "envs/sumo_env.h"

#include <libsumo/libsumo.h>
#include <stdlib.h>

#include <cmath>
#include <condition_variable>
#include <filesystem>
#include <limits>
#include <mutex>
#include <thread>

#include "common/errors.h"

namespace fs = std::filesystem;

namespace plcbc {

namespace {

/// The process's one libsumo simulation: which env holds it, on which thread.
struct LibsumoSlot {
  std::mutex mutex;
  std::condition_variable freed;
  const void* owner = nullptr;
  std::thread::id thread;
};

LibsumoSlot& slot() {
  static LibsumoSlot s;
  return s;
}

void acquire(const void* env) {
  LibsumoSlot& s = slot();
  std::unique_lock<std::mutex> lock(s.mutex);
  if (s.owner == env) return;
  if (s.owner && s.thread == std::this_thread::get_id())
    throw InputError(
        "traffic-sumo: libsumo runs one simulation per process, and another traffic-sumo env "
        "of this thread is in the middle of an episode (finish or destroy it before resetting "
        "this one)");
  s.freed.wait(lock, [&] { return s.owner == nullptr; });
  s.owner = env;
  s.thread = std::this_thread::get_id();
}

void give_back(const void* env) {
  LibsumoSlot& s = slot();
  {
    std::lock_guard<std::mutex> lock(s.mutex);
    if (s.owner != env) return;
    s.owner = nullptr;
  }
  s.freed.notify_all();
}

/// A fresh temporary directory with the generated network; removed with the last env using it.
std::shared_ptr<const SumoFiles> generated_network(const TrafficNetwork& net) {
  std::string tmpl = (fs::temp_directory_path() / "plcbc_sumo_XXXXXX").string();
  if (!mkdtemp(tmpl.data()))
    throw InputError("traffic-sumo: cannot create a temporary directory in " +
                     fs::temp_directory_path().string());
  try {
    return std::shared_ptr<const SumoFiles>(new SumoFiles(write_sumo_network(net, tmpl)),
                                            [](const SumoFiles* f) {
                                              std::error_code ec;
                                              fs::remove_all(f->dir, ec);
                                              delete f;
                                            });
  } catch (...) {
    std::error_code ec;
    fs::remove_all(tmpl, ec);
    throw;
  }
}

}  // namespace

SumoTrafficEnv::SumoTrafficEnv(TrafficParams params)
    : TrafficEnv(params), layout_(sumo_layout(network())) {
  const TrafficNetwork& net = network();
  for (int z = 0; z < net.n_links(); ++z) {
    if (net.demand[z] > 1.0 / kSumoStepLength)
      throw InputError("traffic-sumo: the demand of link " + std::to_string(z + 1) + " (" +
                       std::to_string(net.demand[z] * 3600) +
                       " veh/h) exceeds one vehicle per SUMO step; lower the demand factor");
    routes_.push_back(sumo_routes(net, layout_, z));
  }
  files_ = generated_network(net);
  const int L = net.n_links();
  x_ = net.x0;
  queued_ = handed_ = Eigen::VectorXd::Zero(L);
}

SumoTrafficEnv::SumoTrafficEnv(const SumoTrafficEnv& other)
    : TrafficEnv(other),
      files_(other.files_),
      layout_(other.layout_),
      routes_(other.routes_),
      x_(other.x_),
      queued_(Eigen::VectorXd::Zero(other.queued_.size())),
      handed_(Eigen::VectorXd::Zero(other.handed_.size())) {}

SumoTrafficEnv::~SumoTrafficEnv() { release(); }

void SumoTrafficEnv::release() {
  if (running_) {
    try {
      libsumo::Simulation::close();
    } catch (const std::exception&) {
      // closing a simulation SUMO already ended: nothing left to free
    }
    running_ = false;
  }
  give_back(this);
}

void SumoTrafficEnv::start(std::uint64_t seed) {
  acquire(this);
  if (running_) libsumo::Simulation::close();
  running_ = false;
  try {
    libsumo::Simulation::load({"--net-file", files_->net, "--route-files", files_->routes,
                               "--seed", std::to_string(seed % 2147483647ULL), "--step-length",
                               std::to_string(kSumoStepLength), "--mesosim", "true",
                               "--meso-junction-control", "true", "--time-to-teleport", "-1",
                               "--no-step-log", "true", "--no-warnings", "true",
                               "--duration-log.disable", "true", "--xml-validation", "never"});
  } catch (const std::exception& e) {
    give_back(this);
    throw InputError(std::string("traffic-sumo: SUMO cannot load the generated network: ") +
                     e.what());
  }
  running_ = true;
  signal_.assign(layout_.junctions.size(), "");
  rng_.seed(seed);
  queued_.setZero();
  handed_.setZero();
  entry_of_.clear();
  leaves_by_exit_.clear();
  counters_ = {};
  steps_ = 0;
  last_violations_ = 0;
}

void SumoTrafficEnv::add_vehicle(int z, bool initial) {
  const auto& routes = routes_[static_cast<std::size_t>(z)];
  double u = rng_.uniform01();
  std::size_t k = 0;
  while (k + 1 < routes.size() && u >= routes[k].probability) u -= routes[k++].probability;
  const std::string id = (initial ? "i" : "d") + std::to_string(next_vehicle_++);
  const std::string route = "L" + std::to_string(z + 1) + "_" + std::to_string(k);
  if (initial) {
    libsumo::Vehicle::add(id, route, "car", "now", "best", "random_free", "0");
  } else {
    libsumo::Vehicle::add(id, route, "car", "now", "best", "base", "max");
    queued_[z] -= 1;
  }
  handed_[z] += 1;
  entry_of_[id] = z;
  leaves_by_exit_[id] = routes[k].edges.back().rfind("out_", 0) == 0;
}

void SumoTrafficEnv::place(const Eigen::VectorXd& vehicles) {
  for (int z = 0; z < vehicles.size(); ++z) {
    const long n = std::lround(vehicles[z]);
    for (long i = 0; i < n; ++i) add_vehicle(z, true);
    counters_.initial += static_cast<double>(n);
  }
  double unused = 0;
  second(Eigen::VectorXd::Zero(vehicles.size()), unused);
}

Eigen::VectorXd SumoTrafficEnv::reset(std::uint64_t seed) {
  start(seed);
  const TrafficNetwork& net = network();
  const double s = params().initial_spread;
  Eigen::VectorXd x0(net.n_links());
  for (int z = 0; z < net.n_links(); ++z)
    x0[z] = std::min(net.x_max[z], net.x0[z] * rng_.uniform(1 - s, 1 + s));
  place(x0);
  seed_ = seed;
  return x_;
}

Eigen::VectorXd SumoTrafficEnv::reset_to(const Eigen::VectorXd& state) {
  const TrafficNetwork& net = network();
  const int L = net.n_links();
  if (state.size() != L && state.size() != 2 * L)
    throw InputError("traffic-sumo: a state has " + std::to_string(L) + " link counts, or " +
                     std::to_string(2 * L) + " with the entry queues; got " +
                     std::to_string(state.size()));
  for (int i = 0; i < state.size(); ++i) {
    const double cap = i < L ? net.x_max[i] : std::numeric_limits<double>::infinity();
    if (!std::isfinite(state[i]) || state[i] < 0 || state[i] > cap)
      throw InputError("traffic-sumo: state component " + std::to_string(i + 1) +
                       (i < L ? " (vehicles in link " + std::to_string(i + 1) + ")" : "") +
                       " must be in [0, " + (i < L ? std::to_string(cap) : "inf") + "]");
  }
  start(seed_);
  if (state.size() == 2 * L) queued_ = state.tail(L).array().round().matrix();
  place(state.head(L));
  return x_;
}

void SumoTrafficEnv::second(const Eigen::VectorXd& demand, double& vehicle_hours) {
  const TrafficNetwork& net = network();
  const int L = net.n_links();
  for (int z = 0; z < L; ++z) {
    if (demand[z] > 0 && rng_.uniform01() < demand[z] * kSumoStepLength) {
      queued_[z] += 1;
      counters_.arrived += 1;
    }
    while (queued_[z] > 0 && handed_[z] < net.lanes[z]) add_vehicle(z, false);
  }
  libsumo::Simulation::step();
  for (const std::string& id : libsumo::Simulation::getDepartedIDList()) {
    const auto it = entry_of_.find(id);
    if (it == entry_of_.end()) continue;
    handed_[it->second] -= 1;
    if (id[0] == 'd') counters_.entered += 1;
    entry_of_.erase(it);
  }
  for (const std::string& id : libsumo::Simulation::getArrivedIDList()) {
    const auto it = leaves_by_exit_.find(id);
    if (it == leaves_by_exit_.end()) continue;
    (it->second ? counters_.exited_junction : counters_.exited_inside) += 1;
    leaves_by_exit_.erase(it);
  }
  for (int z = 0; z < L; ++z) {
    int n = 0;
    for (const std::string& e : layout_.link_edges[static_cast<std::size_t>(z)])
      n += libsumo::Edge::getLastStepVehicleNumber(e);
    x_[z] = n;
  }
  vehicle_hours += kSumoStepLength * (x_.sum() + queued_.sum() + handed_.sum()) / 3600.0;
}

StepResult SumoTrafficEnv::step(const Eigen::VectorXd& action) {
  if (!running_)
    throw InputError("traffic-sumo: step without a running episode (reset the env first; an "
                     "episode ends when it is truncated)");
  const TrafficNetwork& net = network();
  // The cycle's programme, driven second by second: SUMO step i shows the phase running at the
  // step's midpoint (so phase ends fall on the 1 s grid, each rounded to the nearest second).
  const Eigen::VectorXd greens = stage_greens(action);
  const int seconds = static_cast<int>(std::lround(net.cycle / kSumoStepLength));
  std::vector<std::vector<SumoPhase>> programme;
  for (int j = 0; j < net.n_junctions(); ++j) programme.push_back(sumo_phases(net, layout_, j, greens));
  const Eigen::VectorXd demand = cycle_demand(rng_);
  double vehicle_hours = 0;
  for (int i = 0; i < seconds; ++i) {
    for (int j = 0; j < net.n_junctions(); ++j) {
      double end = 0;
      for (const SumoPhase& p : programme[static_cast<std::size_t>(j)]) {
        end += p.duration;
        if ((i + 0.5) * kSumoStepLength < end || &p == &programme[static_cast<std::size_t>(j)].back()) {
          std::string& shown = signal_[static_cast<std::size_t>(j)];
          if (shown != p.state) {
            libsumo::TrafficLight::setRedYellowGreenState(layout_.junctions[static_cast<std::size_t>(j)], p.state);
            shown = p.state;
          }
          break;
        }
      }
    }
    second(demand, vehicle_hours);
  }
  ++steps_;
  counters_.max_waiting = std::max(counters_.max_waiting, queued_.sum() + handed_.sum());
  last_violations_ = net.links_above_jam(x_);
  StepResult r;
  r.observation = x_;
  r.reward = -vehicle_hours;
  r.truncated = steps_ >= max_steps();
  if (r.truncated) release();
  return r;
}

Eigen::VectorXd SumoTrafficEnv::state() const {
  Eigen::VectorXd s(2 * x_.size());
  s << x_, queued_ + handed_;
  return s;
}

Eigen::VectorXd SumoTrafficEnv::info() const {
  Eigen::VectorXd v(x_.size() + 1);
  v << x_.cwiseQuotient(network().x_max), queued_.sum() + handed_.sum();
  return v;
}

double SumoTrafficEnv::on_exit_edges() const {
  if (!running_) return 0;
  double n = 0;
  for (const std::string& e : layout_.exit_edge)
    if (!e.empty()) n += libsumo::Edge::getLastStepVehicleNumber(e);
  return n;
}

}  // namespace plcbc
