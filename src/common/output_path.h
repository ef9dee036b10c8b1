#pragma once
#include <string>

namespace plcbc {

/// The file that writing `path` replaces: `path` itself or, if `path` is a symbolic link, the
/// file at the end of its chain of links (which need not exist yet), so writes go through a
/// link and keep it. Throws InputError naming `path` if that file exists and is not a regular
/// file (a directory, a device such as /dev/null or /dev/full, a FIFO, a socket): an atomic
/// rename would replace the device or pipe itself.
std::string output_target(const std::string& path);

/// Throws InputError if `output` and `input` are the same file (after following links, by
/// device and inode), so `-o` can never replace what the command reads. `what` names the
/// input in the message, e.g. "the problem file".
void require_distinct(const std::string& output, const std::string& input, const std::string& what);

}  // namespace plcbc
