#pragma once
#include <string>

namespace plcbc {

/// Writes `contents` to `path` atomically: a temporary file beside it, flushed and fsync'ed,
/// then rename(2). A crash leaves either the old file or the new one, never a partial file.
/// Throws InputError if the directory is not writable.
void write_file_atomic(const std::string& path, const std::string& contents);

/// Whole file as a string; throws InputError naming the path if it cannot be read.
std::string read_file(const std::string& path);

}  // namespace plcbc
