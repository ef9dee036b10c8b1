#pragma once
#include <cstdint>
#include <string>

namespace plcbc {

/// CRC-32 (the IEEE 802.3 / zlib polynomial, reflected, init and final xor 0xFFFFFFFF) of
/// `data`: detects any burst of up to 32 flipped bits and almost every other change. Used to
/// seal checkpoint files; check value: crc32("123456789") = 0xCBF43926.
std::uint32_t crc32(const std::string& data);

/// crc32 as 8 lower-case hex digits.
std::string crc32_hex(const std::string& data);

}  // namespace plcbc
