#include "rl/checkpoint_file.h"

#include <sstream>

#include "common/atomic_file.h"
#include "common/checksum.h"
#include "common/errors.h"

namespace plcbc::rl {
namespace {

constexpr const char* kMagic = "plcbc-checkpoint";
constexpr int kVersion = 2;

}  // namespace

void write_checkpoint_file(const std::string& path, const std::string& payload) {
  std::ostringstream head;
  head << kMagic << " " << kVersion << " " << payload.size() << " " << crc32_hex(payload) << "\n";
  write_file_atomic(path, head.str() + payload);
}

std::string read_checkpoint_file(const std::string& path) {
  const std::string file = read_file(path);
  auto bad = [&](const std::string& what) {
    return InputError("checkpoint '" + path + "': " + what);
  };
  const std::size_t eol = file.find('\n');
  std::istringstream head(file.substr(0, eol == std::string::npos ? 0 : eol));
  std::string magic, crc;
  int version = 0;
  long long size = -1;
  if (eol == std::string::npos || eol > 200 || !(head >> magic >> version >> size >> crc) ||
      magic != kMagic)
    throw bad("not a plcbc checkpoint (no '" + std::string(kMagic) +
              "' header; written by an older plcbc, or another file)");
  if (version != kVersion)
    throw bad("format version " + std::to_string(version) + ", this program reads " +
              std::to_string(kVersion));
  const std::size_t have = file.size() - eol - 1;
  if (size < 0 || static_cast<unsigned long long>(size) != have)
    throw bad("the header announces " + std::to_string(size) + " bytes but " +
              std::to_string(have) + " follow (truncated or extended)");
  std::string payload = file.substr(eol + 1);
  const std::string actual = crc32_hex(payload);
  if (actual != crc)
    throw bad("checksum mismatch (header " + crc + ", contents " + actual +
              "): the file was altered or damaged");
  return payload;
}

}  // namespace plcbc::rl
