#pragma once
#include <filesystem>
#include <random>
#include <string>

#include "common/atomic_file.h"
#include "rl/progress.h"

namespace plcbc::rl::testing {

/// A fresh directory under the system temp dir, removed at scope exit.
struct TempDir {
  std::filesystem::path path;
  explicit TempDir(const std::string& tag) {
    std::random_device rd;
    path =
        std::filesystem::temp_directory_path() / ("plcbc_rl_" + tag + "_" + std::to_string(rd()));
    std::filesystem::create_directories(path);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
  std::string str() const { return path.string(); }
  std::string file(const std::string& name) const { return (path / name).string(); }
};

/// Writes a YAML override file into dir and returns its path.
inline std::string write_config(const TempDir& dir, const std::string& name,
                                const std::string& yaml) {
  const std::string p = dir.file(name);
  write_file_atomic(p, yaml);
  return p;
}

}  // namespace plcbc::rl::testing
