#pragma once
#include <string>

namespace plcbc {

/// Writes `contents` to `path` atomically: a temporary file beside it, flushed and fsync'ed,
/// then rename(2). A crash leaves either the old file or the new one, never a partial file.
/// If `path` is a symbolic link, the file it points to is replaced and the link kept; a
/// `path` (or link target) that exists and is not a regular file (device, FIFO, directory,
/// socket) is refused (see common/output_path.h). Throws InputError if the directory is not
/// writable.
void write_file_atomic(const std::string& path, const std::string& contents);

/// Whole file as a string; throws InputError naming the path if it cannot be read or is a
/// directory.
std::string read_file(const std::string& path);

}  // namespace plcbc
