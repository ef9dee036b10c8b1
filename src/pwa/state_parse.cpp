#include "pwa/state_parse.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <sstream>

#include "common/atomic_file.h"
#include "common/errors.h"

namespace plcbc {

namespace {

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t\r") - b + 1);
}

std::vector<std::string> split(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) out.push_back(trim(item));
  if (!text.empty() && text.back() == ',') out.push_back("");
  return out;
}

bool parse_number(const std::string& s, double& v) {
  if (s.empty()) return false;
  char* end = nullptr;
  errno = 0;
  v = std::strtod(s.c_str(), &end);
  return end == s.c_str() + s.size();
}

}  // namespace

Eigen::VectorXd parse_state(const std::string& text, int n, const std::string& where) {
  const std::vector<std::string> parts = split(text);
  if (static_cast<int>(parts.size()) != n)
    throw InputError(where + ": expected " + std::to_string(n) +
                     " comma-separated components, got " + std::to_string(parts.size()));
  Eigen::VectorXd x(n);
  for (int i = 0; i < n; ++i) {
    const std::string& p = parts[static_cast<std::size_t>(i)];
    if (!parse_number(p, x(i)))
      throw InputError(where + ": component " + std::to_string(i + 1) + " ('" + p +
                       "') is not a number");
    if (std::isnan(x(i)))
      throw InputError(where + ": component " + std::to_string(i + 1) + " is NaN");
  }
  return x;
}

std::vector<Eigen::VectorXd> read_states_csv(const std::string& path, int n) {
  std::stringstream in(read_file(path));
  std::vector<Eigen::VectorXd> out;
  std::string line;
  for (int line_no = 1; std::getline(in, line); ++line_no) {
    if (trim(line).empty()) continue;
    if (line_no == 1) {
      double v;
      const std::vector<std::string> parts = split(line);
      if (!parts.empty() && !parse_number(parts[0], v)) continue;  // header
    }
    out.push_back(parse_state(line, n, path + ":" + std::to_string(line_no)));
  }
  return out;
}

}  // namespace plcbc
