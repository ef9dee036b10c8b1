#include "pwa/state_parse.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <filesystem>
#include <cmath>
#include <cstdlib>
#include <sstream>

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

// A header field: a letter or '_', then letters, digits or '_', and not a number ("inf", "nan").
bool is_column_name(const std::string& s) {
  double v;
  if (s.empty() || !(std::isalpha(static_cast<unsigned char>(s[0])) || s[0] == '_') ||
      parse_number(s, v))
    return false;
  return std::all_of(s.begin(), s.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_';
  });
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

StateCsvReader::StateCsvReader(const std::string& path, int n) : path_(path), n_(n) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw InputError(path + ": is a directory, not a file of states");
  if (std::filesystem::exists(path, ec) && !std::filesystem::is_regular_file(path, ec))
    throw InputError(path + ": not a regular file (a device or FIFO is not read as states)");
  in_.open(path, std::ios::binary);
  if (!in_) throw InputError(path + ": cannot open");
}

bool StateCsvReader::next_line(std::string& line) {
  line.clear();
  std::streambuf* buf = in_.rdbuf();
  // A read error of the file system (EIO: /proc/self/mem, a failing disk) is the file's fault.
  const auto bump = [&] {
    try {
      return buf->sbumpc();
    } catch (const std::ios_base::failure& e) {
      throw InputError(path_ + ": cannot read: " + e.what());
    }
  };
  int c = bump();
  if (c == std::char_traits<char>::eof()) return false;
  ++line_no_;
  for (; c != std::char_traits<char>::eof() && c != '\n'; c = bump()) {
    line.push_back(static_cast<char>(c));
    if (line.size() > kMaxLineBytes)
      throw InputError(path_ + ":" + std::to_string(line_no_) + ": line longer than " +
                       std::to_string(kMaxLineBytes) + " bytes");
  }
  return true;
}

bool StateCsvReader::next(Eigen::VectorXd& x) {
  std::string line;
  while (next_line(line)) {
    if (line_no_ == 1 && line.compare(0, 3, "\xEF\xBB\xBF") == 0) line.erase(0, 3);
    if (trim(line).empty()) continue;
    const std::string where = path_ + ":" + std::to_string(line_no_);
    if (line_no_ == 1) {
      const std::vector<std::string> parts = split(line);
      if (std::all_of(parts.begin(), parts.end(), is_column_name)) {
        if (static_cast<int>(parts.size()) != n_)
          throw InputError(where + ": the header names " + std::to_string(parts.size()) +
                           " columns, the law has " + std::to_string(n_) + " states");
        continue;
      }
    }
    x = parse_state(line, n_, where);
    return true;
  }
  return false;
}

}  // namespace plcbc
