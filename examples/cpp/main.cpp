// solve_certify_export [PROBLEM.yaml [HEADER.h]]: an MPC problem (read from YAML, or the
// double integrator built in code) solved explicitly, certified (sampled check against the
// online QP and the KKT proof on every region), evaluated at one state, and exported as C.
#include <fstream>
#include <iostream>
#include <string>

#include "control/problem_yaml.h"
#include "pwa/certify.h"
#include "pwa/export_c.h"
#include "pwa/kkt_certificate.h"
#include "pwa/locate.h"
#include "pwa/pwa_law.h"

// x+ = [1 1; 0 1] x + [1; 0.5] u, |x| <= 5, |u| <= 1, Q = I, R = 1, N = 5, no terminal cost
// (the same problem as configs/double_integrator_n5.yaml).
plcbc::MpcProblem double_integrator() {
  plcbc::MpcProblem p;
  p.name = "double_integrator_n5";
  p.A = (Eigen::MatrixXd(2, 2) << 1, 1, 0, 1).finished();
  p.B = (Eigen::MatrixXd(2, 1) << 1, 0.5).finished();
  p.c = Eigen::VectorXd::Zero(2);
  p.Q = Eigen::MatrixXd::Identity(2, 2);
  p.R = Eigen::MatrixXd::Identity(1, 1);
  p.horizon = 5;
  p.x_min = p.theta_min = Eigen::Vector2d(-5, -5);
  p.x_max = p.theta_max = Eigen::Vector2d(5, 5);
  p.u_min = Eigen::VectorXd::Constant(1, -1);
  p.u_max = Eigen::VectorXd::Constant(1, 1);
  return p;
}

int main(int argc, char** argv) {
  try {
    const plcbc::MpcProblem problem = argc > 1 ? plcbc::load_problem(argv[1]) : double_integrator();
    const plcbc::PwaLaw law = plcbc::solve_law(problem);
    if (law.info.status != plcbc::MpqpStatus::Solved) {
      std::cerr << problem.name << ": " << plcbc::to_string(law.info.status) << "\n";
      return 3;
    }
    std::cout << problem.name << ": " << law.regions.size() << " regions\n";

    plcbc::CertifySettings settings;
    settings.samples = 2000;
    const plcbc::Certificate sampled = plcbc::certify(law, settings);
    const plcbc::KktCertificate kkt = plcbc::certify_kkt(law);
    std::cout << "sampled: " << sampled.holes << " holes, " << sampled.overlaps
              << " overlaps, max error " << sampled.max_error << "\n"
              << "KKT on every region: " << (kkt.passed() ? "proven" : "NOT proven") << "\n";

    const Eigen::VectorXd x = (problem.theta_min + problem.theta_max) / 2;  // the box's centre
    int region = -1;
    const Eigen::VectorXd u = plcbc::law_safe_action(law, x, &region);
    std::cout << "u0 at the centre of the box: " << u.transpose() << " (region " << region
              << ")\n";

    if (argc > 2) {
      std::ofstream(argv[2]) << plcbc::export_c(law);
      std::cout << "C header: " << argv[2] << "\n";
    }
    return sampled.passed() && kkt.passed() ? 0 : 1;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 2;
  }
}
