#pragma once
// Numbers and tables as C99 literals for the `plcbc deploy` header (rl/deploy.cpp,
// rl/deploy_filter.cpp).
#include <Eigen/Dense>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <string>

#include "common/errors.h"

namespace plcbc::rl {

// %.17e / %.9e: C compilers round decimal literals correctly, so the tables hold the exact bits
// (17 significant digits identify a double, 9 a float); the exponent form is a valid literal
// for every value, -0 included.
inline std::string c_number(double v) {
  if (!std::isfinite(v)) throw InputError("deploy: the trained policy holds a non-finite number");
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17e", v);
  return buf;
}
inline std::string c_number(float v) {
  if (!std::isfinite(v)) throw InputError("deploy: the residual network holds a non-finite number");
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.9ef", static_cast<double>(v));
  return buf;
}

/// The entries of v (Eigen vector, or a matrix in its storage order) separated by commas.
template <class V>
std::string c_table(const V& v) {
  std::string out;
  for (Eigen::Index i = 0; i < static_cast<Eigen::Index>(v.size()); ++i) {
    if (i) out += (i % 6 == 0) ? ",\n    " : ", ";
    out += c_number(v.data()[i]);
  }
  return out;
}

inline std::string c_upper(std::string s) {
  for (char& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return s;
}

}  // namespace plcbc::rl
