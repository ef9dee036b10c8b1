#pragma once
#include <string>

namespace plcbc::rl {

/// The sealed checkpoint file: one header line, then the torch archive bytes:
///   "plcbc-checkpoint 2 <payload bytes> <crc32 of the payload, 8 hex digits>\n"
/// so a truncated, damaged or edited file is recognised before libtorch parses a byte of it.
/// Written atomically (common/atomic_file.h).
void write_checkpoint_file(const std::string& path, const std::string& payload);

/// The verified payload of a checkpoint file; InputError naming the file and what is wrong
/// (no header, another format version, truncated or extended, checksum mismatch).
std::string read_checkpoint_file(const std::string& path);

}  // namespace plcbc::rl
