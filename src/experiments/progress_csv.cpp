#include "experiments/progress_csv.h"

#include <cmath>
#include <limits>
#include <sstream>

#include "common/atomic_file.h"
#include "common/errors.h"

namespace plcbc::exp {
namespace {

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string cell;
  while (std::getline(ss, cell, ',')) out.push_back(cell);
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

}  // namespace

const std::vector<double>& ProgressTable::column(const std::string& name) const {
  const auto it = values.find(name);
  if (it == values.end()) throw InputError("progress table has no column '" + name + "'");
  return it->second;
}

ProgressTable read_progress_csv(const std::string& path) {
  std::stringstream in(read_file(path));
  ProgressTable t;
  std::string line;
  if (!std::getline(in, line)) throw InputError(path + ": empty file (no header)");
  t.columns = split(line);
  for (const auto& c : t.columns) t.values[c];
  int lineno = 1;
  while (std::getline(in, line)) {
    ++lineno;
    if (line.empty()) continue;
    const auto cells = split(line);
    if (cells.size() != t.columns.size()) {
      throw InputError(path + ":" + std::to_string(lineno) + ": expected " +
                       std::to_string(t.columns.size()) + " cells, got " +
                       std::to_string(cells.size()));
    }
    for (std::size_t i = 0; i < cells.size(); ++i) {
      double v = std::numeric_limits<double>::quiet_NaN();
      if (!cells[i].empty()) {
        char* end = nullptr;
        v = std::strtod(cells[i].c_str(), &end);
        if (end == cells[i].c_str()) {
          throw InputError(path + ":" + std::to_string(lineno) + ": column '" + t.columns[i] +
                           "' is not a number: '" + cells[i] + "'");
        }
      }
      t.values[t.columns[i]].push_back(v);
    }
  }
  return t;
}

}  // namespace plcbc::exp
