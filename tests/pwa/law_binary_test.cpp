#include "pwa/law_binary.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>

#include "common/errors.h"
#include "pwa/law_io.h"
#include "pwa/synthetic_laws.h"

namespace plcbc {
namespace {

std::string temp_path(const std::string& name) {
  return (std::filesystem::temp_directory_path() /
          ("plcbc_bin_" + std::to_string(::getpid()) + "_" + name))
      .string();
}

// Header offsets (docs/pwa.md): magic 0, version 8, header size 12, payload size 16,
// checksum 24, regions 32, nx 40, n_vars 44; payload from 48.
template <class T>
void poke(std::string& bytes, std::size_t at, T v) {
  std::memcpy(&bytes[at], &v, sizeof v);
}
template <class T>
T peek(const std::string& bytes, std::size_t at) {
  T v;
  std::memcpy(&v, &bytes[at], sizeof v);
  return v;
}

// The checksum the writer computes, recomputed so that a test can change the payload and
// still pass the checksum (to reach the size checks behind it).
std::uint64_t fnv_words(const std::string& bytes, std::size_t from) {
  std::uint64_t h = 1469598103934665603ULL;
  std::size_t i = from;
  for (; i + 8 <= bytes.size(); i += 8) h = (h ^ peek<std::uint64_t>(bytes, i)) * 1099511628211ULL;
  if (i < bytes.size()) {
    std::uint64_t w = 0;
    std::memcpy(&w, &bytes[i], bytes.size() - i);
    h = (h ^ w) * 1099511628211ULL;
  }
  return h;
}

// Writes `bytes` to a file and expects load_law to throw an InputError naming the file and
// containing `what`.
void expect_rejected(const std::string& bytes, const std::string& what) {
  const std::string path = temp_path("bad.bin");
  std::ofstream(path, std::ios::binary) << bytes;
  try {
    load_law(path);
    ADD_FAILURE() << "no InputError for: " << what;
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(path), std::string::npos) << msg;
    EXPECT_NE(msg.find(what), std::string::npos) << msg;
  }
  std::remove(path.c_str());
}

const std::string& good_bytes() {
  static const std::string b = law_to_binary(synthetic::kuhn_law(3, 2, 3));
  return b;
}

TEST(LawBinary, StartsWithTheDocumentedHeader) {
  const std::string& b = good_bytes();
  const PwaLaw law = synthetic::kuhn_law(3, 2, 3);
  EXPECT_EQ(b.compare(0, 8, "PLCBCLAW"), 0);
  EXPECT_EQ(peek<std::uint32_t>(b, 8), kLawBinaryVersion);
  EXPECT_EQ(peek<std::uint32_t>(b, 12), 48u);
  EXPECT_EQ(peek<std::uint64_t>(b, 16), b.size() - 48);
  EXPECT_EQ(peek<std::uint64_t>(b, 24), fnv_words(b, 48));
  EXPECT_EQ(peek<std::uint64_t>(b, 32), law.regions.size());
  EXPECT_EQ(peek<std::uint32_t>(b, 40), 3u);
  EXPECT_EQ(peek<std::uint32_t>(b, 44), static_cast<std::uint32_t>(law.problem.horizon));
  EXPECT_TRUE(is_binary_law(b));
  EXPECT_FALSE(is_binary_law("{\"format\": \"plcbc-law\"}"));
}

TEST(LawBinary, ReadByContentWhateverTheName) {
  const std::string path = temp_path("law_named.json");  // binary content, .json name
  std::ofstream(path, std::ios::binary) << good_bytes();
  EXPECT_EQ(load_law(path).regions.size(), synthetic::kuhn_law(3, 2, 3).regions.size());
  std::remove(path.c_str());
}

TEST(LawBinary, WrongMagicIsRejected) {
  std::string b = good_bytes();
  b[7] = 'X';  // no longer the binary magic: read as JSON, which it is not
  expect_rejected(b, "malformed JSON");
  EXPECT_THROW(law_from_binary(b, "x.bin"), InputError);
}

TEST(LawBinary, WrongVersionIsRejected) {
  std::string b = good_bytes();
  poke<std::uint32_t>(b, 8, 2);
  expect_rejected(b, "version 2");
}

TEST(LawBinary, TruncatedFilesAreRejected) {
  const std::string& b = good_bytes();
  expect_rejected(b.substr(0, 20), "truncated");              // inside the header
  expect_rejected(b.substr(0, b.size() - 8), "truncated");    // inside the payload
  expect_rejected(b + std::string(8, '\0'), "extended file");  // trailing bytes
}

TEST(LawBinary, FlippedBitFailsTheChecksum) {
  std::string b = good_bytes();
  b[b.size() / 2] ^= 0x10;
  expect_rejected(b, "checksum mismatch");
}

TEST(LawBinary, SizesThatDoNotAddUpAreRejected) {
  // A region count the file cannot hold, with a valid checksum.
  std::string b = good_bytes();
  poke<std::uint64_t>(b, 32, 1ULL << 60);
  expect_rejected(b, "more than the file can hold");
  // One row more in region 0's count: the arrays no longer fill the payload.
  b = good_bytes();
  const std::uint64_t meta = peek<std::uint64_t>(b, 48);
  const std::size_t counts = 48 + (8 + meta + 7) / 8 * 8;
  poke<std::uint32_t>(b, counts, peek<std::uint32_t>(b, counts) + 1);
  poke<std::uint64_t>(b, 24, fnv_words(b, 48));
  expect_rejected(b, "sizes do not add up");
  // nx that is not the problem's.
  b = good_bytes();
  poke<std::uint32_t>(b, 40, 4);
  expect_rejected(b, "do not match its problem");
}

TEST(LawBinary, NonFiniteDataIsRejected) {
  PwaLaw law = synthetic::kuhn_law(2, 2, 3);
  law.regions[1].F(0, 0) = std::nan("");
  expect_rejected(law_to_binary(law), "region 1: H, F and g must be finite");
}

}  // namespace
}  // namespace plcbc
