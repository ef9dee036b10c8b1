// The C++ side of bench/python_evaluate.py: a law's region and outputs for a file of states,
// in one C++ program (no Python), as Python's law.evaluate computes them: PointLocator(law)
// (the default locator), locate, then region_u0 where a region holds the state. Usage:
//   law_evaluate_bench LAW STATES.f64 N [--threads T] [--repeats R]
// STATES.f64 holds k x N doubles, row-major (numpy's X.tofile). Prints one CSV row:
// threads,states,inside,wall_s,thread_cpu_s (best of R passes; thread CPU only with T = 1,
// where the calling thread does all the work) and a checksum of the outputs.
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "bench/cpu_time.h"
#include "pwa/law_io.h"
#include "pwa/locate.h"

int main(int argc, char** argv) {
  if (argc < 4) {
    std::fprintf(stderr,
                 "usage: law_evaluate_bench LAW STATES.f64 N [--threads T] [--repeats R]\n");
    return 2;
  }
  const plcbc::PwaLaw law = plcbc::load_law(argv[1]);
  const int n = std::stoi(argv[3]);
  int threads = 1, repeats = 3;
  for (int i = 4; i + 1 < argc; i += 2) {
    const std::string opt = argv[i];
    if (opt == "--threads")
      threads = std::stoi(argv[i + 1]);
    else if (opt == "--repeats")
      repeats = std::stoi(argv[i + 1]);
  }
  if (n != law.nx()) {
    std::fprintf(stderr, "N = %d but the law's parameter has %d entries\n", n, law.nx());
    return 2;
  }
  std::ifstream in(argv[2], std::ios::binary | std::ios::ate);
  const std::size_t bytes = static_cast<std::size_t>(in.tellg());
  std::vector<double> xs(bytes / sizeof(double));
  in.seekg(0);
  in.read(reinterpret_cast<char*>(xs.data()), static_cast<std::streamsize>(bytes));
  const long k = static_cast<long>(xs.size()) / n;
  const int m = law.nu();
  std::vector<double> u(static_cast<std::size_t>(k) * m);
  std::vector<long> region(static_cast<std::size_t>(k));
  const plcbc::PointLocator loc(law);

  double best_wall = std::numeric_limits<double>::infinity();
  double best_cpu = std::numeric_limits<double>::infinity();
  tbb::task_arena arena(threads > 0 ? threads : tbb::task_arena::automatic);
  for (int pass = 0; pass < repeats; ++pass) {
    const auto start = std::chrono::steady_clock::now();
    const long long cpu0 = plcbc::bench::thread_cpu_ns();
    arena.execute([&] {
      tbb::parallel_for(tbb::blocked_range<long>(0, k, 256), [&](const auto& range) {
        Eigen::VectorXd xi(n);
        for (long i = range.begin(); i < range.end(); ++i) {
          for (int j = 0; j < n; ++j) xi(j) = xs[static_cast<std::size_t>(i * n + j)];
          const int r = loc.locate(xi);
          region[static_cast<std::size_t>(i)] = r;
          if (r == plcbc::kOutside) {
            for (int j = 0; j < m; ++j)
              u[static_cast<std::size_t>(i * m + j)] = std::numeric_limits<double>::quiet_NaN();
          } else {
            const Eigen::VectorXd ui = plcbc::region_u0(law, r, xi);
            for (int j = 0; j < m; ++j) u[static_cast<std::size_t>(i * m + j)] = ui(j);
          }
        }
      });
    });
    const double cpu = 1e-9 * static_cast<double>(plcbc::bench::thread_cpu_ns() - cpu0);
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    best_wall = std::min(best_wall, wall);
    best_cpu = std::min(best_cpu, cpu);
  }
  long inside = 0;
  double checksum = 0.0;
  for (long i = 0; i < k; ++i)
    if (region[static_cast<std::size_t>(i)] >= 0) {
      ++inside;
      checksum += u[static_cast<std::size_t>(i * m)];
    }
  std::printf("threads,states,inside,wall_s,thread_cpu_s,checksum\n");
  std::printf("%d,%ld,%ld,%.4f,%.4f,%.17g\n", threads, k, inside, best_wall,
              threads == 1 ? best_cpu : std::nan(""), checksum);
  return 0;
}
