#pragma once
#include <string>
#include <vector>

#include "control/condense.h"
#include "mpqp/critical_region.h"

namespace plcbc {

/// Byte encodings of what the ranks of one solve send each other (same build, same machine
/// word order): the condensed problem, which rank 0 reads and broadcasts, and the regions,
/// which every rank sends to rank 0 for the law. read_* inverts write_* exactly (the doubles'
/// bits); a truncated or malformed message throws std::runtime_error.
std::string write_mpqp(const MpQp& qp);
MpQp read_mpqp(const std::string& bytes);

void append_region(std::string& out, const CriticalRegion& r);
/// Appends the regions of `bytes` (a sequence of append_region) to `out`.
void read_regions(const std::string& bytes, std::vector<CriticalRegion>& out);

}  // namespace plcbc
