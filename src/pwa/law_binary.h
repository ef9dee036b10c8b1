#pragma once
#include <string>

#include "pwa/pwa_law.h"

namespace plcbc {

/// The compact binary law file (docs/pwa.md, "The binary law file"): a 56-byte header
/// (magic "PLCBCLAW", version, stored payload size, checksum, counts, raw payload size) and a
/// zstd-compressed payload of raw little-endian arrays (the problem and solver record as a
/// small JSON text, then per-region row and active-set counts, then H, k, F, g, Chebyshev
/// centres and radii as doubles and the active sets as int32). Doubles are stored as their
/// bits and zstd is lossless, so save -> load is exact. Version 1 (48-byte header, the same
/// payload uncompressed) is still read.
inline constexpr char kLawBinaryMagic[8] = {'P', 'L', 'C', 'B', 'C', 'L', 'A', 'W'};
inline constexpr unsigned kLawBinaryVersion = 2;

std::string law_to_binary(const PwaLaw& law);
/// InputError "<origin>: ..." for a wrong magic or version, a bad checksum, a truncated file,
/// sizes that do not add up, or non-finite H, F, g.
PwaLaw law_from_binary(const std::string& bytes, const std::string& origin);

/// True if `bytes` starts with the binary magic (how load_law tells the formats apart).
bool is_binary_law(const std::string& bytes);

}  // namespace plcbc
