#pragma once
#include <sys/resource.h>

namespace plcbc {

/// This process's peak resident memory so far, in MB (it never decreases).
inline double peak_rss_mb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_maxrss) / 1024.0;  // ru_maxrss is in kB on Linux
}

}  // namespace plcbc
