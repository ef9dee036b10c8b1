#pragma once
#include <map>
#include <string>
#include <vector>

namespace plcbc::exp {

/// A run's DIR/progress.csv, by column name. Empty cells (eval_return between evaluations)
/// are NaN. Throws InputError naming the file and line for a malformed row.
struct ProgressTable {
  std::vector<std::string> columns;
  std::map<std::string, std::vector<double>> values;

  std::size_t rows() const { return values.empty() ? 0 : values.begin()->second.size(); }
  const std::vector<double>& column(const std::string& name) const;  // InputError if absent
  bool has(const std::string& name) const { return values.count(name) > 0; }
};

ProgressTable read_progress_csv(const std::string& path);

}  // namespace plcbc::exp
