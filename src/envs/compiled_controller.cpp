#include "envs/compiled_controller.h"

#include <dlfcn.h>
#include <unistd.h>

#include <cctype>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <vector>

#include "common/atomic_file.h"
#include "common/errors.h"
#include "envs/run_program.h"

namespace fs = std::filesystem;

namespace plcbc {

namespace {

std::string upper(std::string s) {
  for (char& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return s;
}

}  // namespace

CompiledController::CompiledController(const std::string& header) {
  const std::string text = read_file(header);
  std::smatch m;
  static const std::regex control_re(
      R"(static inline int ([A-Za-z_][A-Za-z0-9_]*)_control\(const double \*obs, double \*u\))");
  if (!std::regex_search(text, m, control_re))
    throw InputError(header + ": not a plcbc deploy header (no PREFIX_control(const double "
                     "*obs, double *u))");
  prefix_ = m[1];
  std::string tmpl = (fs::temp_directory_path() / "plcbc_header_XXXXXX").string();
  if (!mkdtemp(tmpl.data())) throw std::runtime_error("rollout: cannot create a temp directory");
  dir_ = tmpl;
  const std::string P = prefix_, U = upper(prefix_);
  const fs::path wrapper = fs::path(dir_) / "controller.c", so = fs::path(dir_) / "controller.so",
                 log = fs::path(dir_) / "cc.log";
  {
    std::ofstream w(wrapper);
    w << "#include \"" << fs::absolute(header).string() << "\"\n"
      << "int plcbc_deployed_control(const double *obs, double *u);\n"
      << "int plcbc_deployed_control_state(const double *obs, const double *x, double *u);\n"
      << "int plcbc_deployed_dims(int which);\n"
      << "int plcbc_deployed_control(const double *obs, double *u) { return " << P
      << "_control(obs, u); }\n"
      << "int plcbc_deployed_control_state(const double *obs, const double *x, double *u) {\n"
      << "  return " << P << "_control_state(obs, x, u);\n}\n"
      << "int plcbc_deployed_dims(int which) {\n"
      << "  return which == 0 ? " << U << "_OBS_DIM : which == 1 ? " << U << "_X_DIM : which == 2 ? "
      << U << "_U_DIM : which == 3 ? " << U << "_RUN_FILTER && !" << U << "_HAS_FILTER : " << U
      << "_HAS_FILTER;\n}\n";
  }
  const int rc = run_program({"cc", "-std=c99", "-O2", "-Wall", "-Wextra", "-Werror", "-fPIC",
                              "-shared", "-o", so.string(), wrapper.string(), "-lm"},
                             log.string());
  if (rc != 0) {
    const std::string why = fs::exists(log) ? read_file(log.string()) : "";
    std::error_code ec;
    fs::remove_all(dir_, ec);
    throw InputError(header + ": does not compile with cc -std=c99 -O2 -Wall -Wextra -Werror" +
                     (rc < 0 ? std::string(" (cannot run cc)") : first_lines(why, 6)));
  }
  handle_ = dlopen(so.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!handle_) {
    const std::string why = dlerror();
    std::error_code ec;
    fs::remove_all(dir_, ec);
    throw std::runtime_error("rollout: dlopen of the compiled header failed: " + why);
  }
  control_ = reinterpret_cast<int (*)(const double*, double*)>(
      dlsym(handle_, "plcbc_deployed_control"));
  control_state_ = reinterpret_cast<int (*)(const double*, const double*, double*)>(
      dlsym(handle_, "plcbc_deployed_control_state"));
  auto dims = reinterpret_cast<int (*)(int)>(dlsym(handle_, "plcbc_deployed_dims"));
  if (!control_ || !control_state_ || !dims) {
    dlclose(handle_);
    std::error_code ec;
    fs::remove_all(dir_, ec);
    throw std::logic_error("rollout: the compiled wrapper lacks its entry points");
  }
  obs_dim_ = dims(0);
  x_dim_ = dims(1);
  u_dim_ = dims(2);
  filter_missing_ = dims(3) != 0;
  has_filter_ = dims(4) != 0;
}

CompiledController::~CompiledController() {
  if (handle_) dlclose(handle_);
  std::error_code ec;
  if (!dir_.empty()) fs::remove_all(dir_, ec);
}

}  // namespace plcbc
