#include "common/output_path.h"

#include <filesystem>
#include <system_error>

#include "common/errors.h"

namespace fs = std::filesystem;

namespace plcbc {
namespace {

const char* kind_name(fs::file_type t) {
  switch (t) {
    case fs::file_type::directory:
      return "a directory";
    case fs::file_type::character:
      return "a character device";
    case fs::file_type::block:
      return "a block device";
    case fs::file_type::fifo:
      return "a FIFO (named pipe)";
    case fs::file_type::socket:
      return "a socket";
    default:
      return "not a regular file";
  }
}

}  // namespace

std::string output_target(const std::string& path) {
  fs::path p = path;
  std::error_code ec;
  for (int hops = 0; fs::is_symlink(fs::symlink_status(p, ec)); ++hops) {
    if (hops == 40)
      throw InputError("cannot write '" + path + "': too many levels of symbolic links");
    const fs::path to = fs::read_symlink(p, ec);
    if (ec) throw InputError("cannot write '" + path + "': " + ec.message());
    p = to.is_absolute() ? to : p.parent_path() / to;
  }
  const fs::file_status st = fs::status(p, ec);
  if (fs::exists(st) && !fs::is_regular_file(st)) {
    const std::string via = p.string() == path ? "" : " (a link to '" + p.string() + "')";
    throw InputError("refusing to write '" + path + "'" + via + ": it is " + kind_name(st.type()) +
                     ", not a regular file");
  }
  return p.string();
}

void require_distinct(const std::string& output, const std::string& input,
                      const std::string& what) {
  std::error_code ec;
  if (fs::equivalent(output, input, ec) && !ec)
    throw InputError("refusing to write '" + output + "': it is " + what + " ('" + input +
                     "'); write the output elsewhere");
}

}  // namespace plcbc
