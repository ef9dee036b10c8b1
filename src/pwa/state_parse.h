#pragma once
#include <Eigen/Dense>
#include <string>
#include <vector>

// Parsing states given on the command line or in a CSV file (one state per line).
namespace plcbc {

/// "x1,x2,..." -> a vector of exactly `n` finite-or-infinite numbers (NaN rejected). Throws
/// InputError naming `where` (e.g. "--x" or "points.csv:7") and the component.
Eigen::VectorXd parse_state(const std::string& text, int n, const std::string& where);

/// One state per line, comma-separated; blank lines are skipped, and a first line that is not
/// numeric is taken as a header and skipped. Errors name the file and the line number.
std::vector<Eigen::VectorXd> read_states_csv(const std::string& path, int n);

}  // namespace plcbc
