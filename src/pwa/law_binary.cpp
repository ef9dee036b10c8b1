#include "pwa/law_binary.h"

#include <cstdint>
#include <cstring>
#include <limits>
#include <memory>
#include <vector>
#include <nlohmann/json.hpp>
#include <zstd.h>

#include "common/errors.h"
#include "pwa/law_check.h"
#include "pwa/law_io.h"

namespace plcbc {

namespace {

static_assert(sizeof(double) == 8 && std::numeric_limits<double>::is_iec559, "IEEE doubles");
constexpr std::size_t kHeaderBytesV1 = 48;  // version 1: the payload stored as is
constexpr std::size_t kHeaderBytes = 56;    // version 2: + the payload's size before compression
// zstd level 3 (its default): on the quadcopter law 3.7x smaller than the raw payload in ~1 s;
// higher levels gain a few percent for several times the time.
constexpr int kZstdLevel = 3;
// A payload that claims to grow more than this when decompressed is corrupt (a law's payload
// compresses ~4x; the bound keeps a forged size from allocating terabytes).
constexpr std::uint64_t kMaxExpansion = 1024;

bool little_endian() {
  const std::uint32_t one = 1;
  unsigned char b;
  std::memcpy(&b, &one, 1);
  return b == 1;
}

// FNV-1a over the payload as 64-bit words (the tail zero-padded): fast on hundreds of MB and
// catches any flipped bit.
std::uint64_t checksum(const char* data, std::size_t n) {
  std::uint64_t h = 1469598103934665603ULL;
  std::size_t i = 0;
  for (; i + 8 <= n; i += 8) {
    std::uint64_t w;
    std::memcpy(&w, data + i, 8);
    h = (h ^ w) * 1099511628211ULL;
  }
  if (i < n) {
    std::uint64_t w = 0;
    std::memcpy(&w, data + i, n - i);
    h = (h ^ w) * 1099511628211ULL;
  }
  return h;
}

class Writer {
 public:
  template <class T>
  void put(const T& v) {
    append(&v, sizeof v);
  }
  void append(const void* p, std::size_t n) {
    const char* c = static_cast<const char*>(p);
    out.insert(out.end(), c, c + n);
  }
  void align8() { out.resize((out.size() + 7) / 8 * 8, '\0'); }
  std::string out;
};

// Reads the payload in order, either from memory (the header; a version-1 payload) or straight
// out of a zstd frame into each destination (version 2: no buffer of the whole payload, whose
// allocation would cost more than the decompression itself).
class Reader {
 public:
  Reader(const char* data, std::size_t size, const std::string& origin)
      : data_(data), size_(size), origin_(origin) {}
  // `size` is the frame's content size (checked by the caller).
  Reader(const char* frame, std::size_t frame_bytes, std::size_t size, const std::string& origin)
      : size_(size), origin_(origin), zstd_(ZSTD_createDCtx()), in_{frame, frame_bytes, 0} {
    if (!zstd_) throw std::bad_alloc();
  }
  ~Reader() { ZSTD_freeDCtx(zstd_); }
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;

  template <class T>
  T get(const char* what) {
    T v;
    read(&v, sizeof v, what);
    return v;
  }
  void read(void* dst, std::size_t n, const char* what) {
    if (n > size_ - pos_)
      throw InputError(origin_ + ": truncated binary law (while reading " + what + ")");
    if (n == 0) return;
    if (zstd_)
      inflate(dst, n, what);
    else
      std::memcpy(dst, data_ + pos_, n);
    pos_ += n;
  }
  void align8() {
    char pad[8];
    const std::size_t n = std::min(size_, (pos_ + 7) / 8 * 8) - pos_;
    if (n > 0) read(pad, n, "padding");
  }
  std::size_t remaining() const { return size_ - pos_; }

 private:
  // Copies n bytes out of a 1 MiB window that is refilled from the frame (one zstd call per
  // window; the arrays of one region are a few hundred bytes each).
  void inflate(void* dst, std::size_t n, const char* what) {
    char* out = static_cast<char*>(dst);
    while (n > 0) {
      if (window_pos_ == window_.size()) refill(what);
      const std::size_t take = std::min(n, window_.size() - window_pos_);
      std::memcpy(out, window_.data() + window_pos_, take);
      window_pos_ += take;
      out += take;
      n -= take;
    }
  }
  void refill(const char* what) {
    window_.resize(std::min<std::size_t>(kWindow, size_ - inflated_));
    ZSTD_outBuffer out{window_.data(), window_.size(), 0};
    while (out.pos < out.size) {
      const std::size_t in_before = in_.pos, out_before = out.pos;
      const std::size_t ret = ZSTD_decompressStream(zstd_, &out, &in_);
      if (ZSTD_isError(ret))
        throw InputError(origin_ + ": binary law payload does not decompress (" +
                         ZSTD_getErrorName(ret) + ", while reading " + what + "; corrupted file)");
      if (in_.pos == in_before && out.pos == out_before)
        throw InputError(origin_ + ": binary law payload ends early (while reading " + what +
                         "; corrupted file)");
    }
    inflated_ += window_.size();
    window_pos_ = 0;
  }

  static constexpr std::size_t kWindow = std::size_t{1} << 20;
  const char* data_ = nullptr;
  std::size_t size_, pos_ = 0;
  const std::string& origin_;
  ZSTD_DCtx* zstd_ = nullptr;
  ZSTD_inBuffer in_{nullptr, 0, 0};
  std::vector<char> window_;
  std::size_t window_pos_ = 0, inflated_ = 0;
};

}  // namespace

bool is_binary_law(const std::string& bytes) {
  return bytes.size() >= sizeof kLawBinaryMagic &&
         std::memcmp(bytes.data(), kLawBinaryMagic, sizeof kLawBinaryMagic) == 0;
}

namespace {

// The payload before compression (docs/pwa.md): metadata, counts, then the arrays.
std::string raw_payload(const PwaLaw& law) {
  Writer p;
  const std::string meta =
      nlohmann::json{{"problem", problem_to_json(law.problem)},
                     {"solver", law_to_json(PwaLaw{law.problem, {}, law.info})["solver"]}}
          .dump();
  // Its size, reserved: grown by doubling, the old and the new buffer would both be touched
  // (up to twice the payload).
  std::size_t doubles = 0, ints = 0;
  for (const CriticalRegion& r : law.regions) {
    doubles += static_cast<std::size_t>(r.H.size() + r.k.size() + r.F.size() + r.g.size() +
                                        r.chebyshev_center.size()) +
               1;
    ints += r.active_set.size();
  }
  p.out.reserve(8 + meta.size() + 7 + 8 * law.regions.size() + 7 + 8 * doubles + 4 * ints + 7);
  p.put(static_cast<std::uint64_t>(meta.size()));
  p.append(meta.data(), meta.size());
  p.align8();
  for (const CriticalRegion& r : law.regions) p.put(static_cast<std::uint32_t>(r.H.rows()));
  for (const CriticalRegion& r : law.regions)
    p.put(static_cast<std::uint32_t>(r.active_set.size()));
  p.align8();
  // Eigen is column-major: write H and F row by row.
  for (const CriticalRegion& r : law.regions)
    for (Eigen::Index i = 0; i < r.H.rows(); ++i)
      for (Eigen::Index j = 0; j < r.H.cols(); ++j) p.put(r.H(i, j));
  for (const CriticalRegion& r : law.regions) p.append(r.k.data(), sizeof(double) * r.k.size());
  for (const CriticalRegion& r : law.regions)
    for (Eigen::Index i = 0; i < r.F.rows(); ++i)
      for (Eigen::Index j = 0; j < r.F.cols(); ++j) p.put(r.F(i, j));
  for (const CriticalRegion& r : law.regions) p.append(r.g.data(), sizeof(double) * r.g.size());
  for (const CriticalRegion& r : law.regions)
    p.append(r.chebyshev_center.data(), sizeof(double) * r.chebyshev_center.size());
  for (const CriticalRegion& r : law.regions) p.put(r.chebyshev_radius);
  for (const CriticalRegion& r : law.regions)
    for (int a : r.active_set) p.put(static_cast<std::int32_t>(a));
  p.align8();
  return std::move(p.out);
}

// The compressed payload, in a buffer of zstd's worst case (about the raw size) left
// uninitialised, so that only the pages zstd writes are touched (on the quadcopter's law 77 of
// 268 MB).
struct Compressed {
  std::unique_ptr<char[]> data;
  std::size_t size = 0;
};

Compressed compress(const std::string& raw) {
  const std::size_t bound = ZSTD_compressBound(raw.size());
  Compressed out{std::unique_ptr<char[]>(new char[bound]), 0};
  out.size = ZSTD_compress(out.data.get(), bound, raw.data(), raw.size(), kZstdLevel);
  if (ZSTD_isError(out.size))
    throw std::runtime_error(std::string("binary law: zstd compression failed: ") +
                             ZSTD_getErrorName(out.size));
  return out;
}

// The frame's announced content size must be the header's raw size, itself plausible for the
// stored bytes (a forged size must not allocate terabytes); InputError naming `origin`.
void check_frame(const char* data, std::size_t n, std::uint64_t size, const std::string& origin) {
  if (size > kMaxExpansion * n + (1u << 20))
    throw InputError(origin + ": binary law announces " + std::to_string(size) +
                     " bytes of payload from " + std::to_string(n) +
                     " compressed bytes (corrupted header)");
  if (ZSTD_getFrameContentSize(data, n) != size)
    throw InputError(origin + ": binary law payload is not one zstd frame of " +
                     std::to_string(size) + " bytes (corrupted file)");
  const std::size_t frame_bytes = ZSTD_findFrameCompressedSize(data, n);
  if (ZSTD_isError(frame_bytes) || frame_bytes != n)
    throw InputError(origin + ": binary law payload has " +
                     (ZSTD_isError(frame_bytes) ? std::string("no complete zstd frame")
                                                : std::to_string(n - frame_bytes) +
                                                      " bytes after its zstd frame") +
                     " (corrupted file)");
}

}  // namespace

std::string law_to_binary(const PwaLaw& law) {
  if (!little_endian()) throw std::logic_error("binary law files are little-endian only");
  const std::string raw = raw_payload(law);
  const Compressed stored = compress(raw);
  Writer h;
  h.out.reserve(kHeaderBytes + stored.size);  // the file in one allocation
  h.append(kLawBinaryMagic, sizeof kLawBinaryMagic);
  h.put(static_cast<std::uint32_t>(kLawBinaryVersion));
  h.put(static_cast<std::uint32_t>(kHeaderBytes));
  h.put(static_cast<std::uint64_t>(stored.size));
  h.put(checksum(stored.data.get(), stored.size));
  h.put(static_cast<std::uint64_t>(law.regions.size()));
  h.put(static_cast<std::uint32_t>(law.nx()));
  h.put(static_cast<std::uint32_t>(law.problem.n_vars()));
  h.put(static_cast<std::uint64_t>(raw.size()));
  h.append(stored.data.get(), stored.size);
  return std::move(h.out);
}

PwaLaw law_from_binary(const std::string& bytes, const std::string& origin) {
  if (!little_endian()) throw std::logic_error("binary law files are little-endian only");
  if (!is_binary_law(bytes)) throw InputError(origin + ": not a binary plcbc law (wrong magic)");
  auto truncated_header = [&](std::size_t expected) {
    return InputError(origin + ": truncated binary law (header of " + std::to_string(bytes.size()) +
                      " bytes, expected " + std::to_string(expected) + ")");
  };
  if (bytes.size() < 12) throw truncated_header(kHeaderBytesV1);
  Reader hr(bytes.data(), bytes.size(), origin);
  char magic[8];
  hr.read(magic, 8, "magic");
  const auto version = hr.get<std::uint32_t>("version");
  if (version != 1 && version != kLawBinaryVersion)
    throw InputError(origin + ": binary law version " + std::to_string(version) +
                     ", this program reads versions 1 and " + std::to_string(kLawBinaryVersion));
  const std::size_t expected_header = version == 1 ? kHeaderBytesV1 : kHeaderBytes;
  if (bytes.size() < expected_header) throw truncated_header(expected_header);
  const auto header_bytes = hr.get<std::uint32_t>("header size");
  const auto payload_bytes = hr.get<std::uint64_t>("payload size");
  const auto sum = hr.get<std::uint64_t>("checksum");
  const auto n_regions = hr.get<std::uint64_t>("region count");
  const auto nx = hr.get<std::uint32_t>("nx");
  const auto nv = hr.get<std::uint32_t>("n_vars");
  const std::uint64_t raw_bytes =
      version == 1 ? payload_bytes : hr.get<std::uint64_t>("raw payload size");
  if (header_bytes != expected_header)
    throw InputError(origin + ": binary law header size " + std::to_string(header_bytes) +
                     ", expected " + std::to_string(expected_header));
  if (payload_bytes != bytes.size() - expected_header)
    throw InputError(origin + ": binary law is " + std::to_string(bytes.size()) +
                     " bytes, its header announces " + std::to_string(expected_header) + " + " +
                     std::to_string(payload_bytes) + " (truncated or extended file)");
  const char* stored = bytes.data() + expected_header;
  if (checksum(stored, payload_bytes) != sum)
    throw InputError(origin + ": binary law checksum mismatch (corrupted file)");
  // Version 2 stores the payload as one zstd frame; version 1 as is.
  if (version != 1) check_frame(stored, payload_bytes, raw_bytes, origin);
  std::unique_ptr<Reader> reader =
      version == 1 ? std::make_unique<Reader>(stored, payload_bytes, origin)
                   : std::make_unique<Reader>(stored, payload_bytes, raw_bytes, origin);
  Reader& r = *reader;
  const auto meta_bytes = r.get<std::uint64_t>("metadata size");
  if (meta_bytes > r.remaining())
    throw InputError(origin + ": binary law metadata size does not fit the file");
  std::string meta(meta_bytes, '\0');
  r.read(meta.data(), meta_bytes, "metadata");
  r.align8();
  nlohmann::json mj;
  try {
    mj = nlohmann::json::parse(meta);
  } catch (const nlohmann::json::parse_error& e) {
    throw InputError(origin + ": binary law metadata is not JSON: " + e.what());
  }
  if (!mj.is_object() || !mj.contains("problem") || !mj.contains("solver"))
    throw InputError(origin + ": binary law metadata lacks 'problem' or 'solver'");
  PwaLaw law;
  law.problem = problem_from_json(mj["problem"], origin);
  law.info = law_from_json(nlohmann::json{{"format", "plcbc-law"},
                                          {"version", 1},
                                          {"problem", mj["problem"]},
                                          {"regions", nlohmann::json::array()},
                                          {"solver", mj["solver"]}},
                           origin)
                 .info;
  if (static_cast<int>(nx) != law.problem.n_parameters() ||
      static_cast<int>(nv) != law.problem.n_vars())
    throw InputError(origin + ": binary law sizes (nx " + std::to_string(nx) + ", n_vars " +
                     std::to_string(nv) + ") do not match its problem");
  // Every count must fit in what is left, before anything is allocated from it.
  if (n_regions > r.remaining() / 8)
    throw InputError(origin + ": binary law announces " + std::to_string(n_regions) +
                     " regions, more than the file can hold");
  std::vector<std::uint32_t> rows(n_regions), n_active(n_regions);
  r.read(rows.data(), 4 * n_regions, "row counts");
  r.read(n_active.data(), 4 * n_regions, "active-set sizes");
  r.align8();
  std::uint64_t total_rows = 0, total_active = 0;
  for (std::uint64_t i = 0; i < n_regions; ++i) {
    total_rows += rows[i];
    total_active += n_active[i];
  }
  const std::uint64_t doubles = total_rows * (nx + 1ULL) + n_regions * (nv * (nx + 1ULL)) +
                                n_regions * (nx + 1ULL);
  const std::uint64_t expected = doubles * 8 + total_active * 4;
  if (total_rows > raw_bytes || total_active > raw_bytes ||
      (expected + 7) / 8 * 8 != r.remaining())
    throw InputError(origin + ": binary law sizes do not add up (" + std::to_string(n_regions) +
                     " regions, " + std::to_string(total_rows) + " rows, " +
                     std::to_string(total_active) + " active rows need " +
                     std::to_string(expected) + " bytes, " + std::to_string(r.remaining()) +
                     " remain)");
  law.regions.resize(n_regions);
  const Eigen::Index n = nx, m = nv;
  for (std::uint64_t i = 0; i < n_regions; ++i) {
    CriticalRegion& cr = law.regions[i];
    cr.H.resize(rows[i], n);
    cr.k.resize(rows[i]);
    cr.F.resize(m, n);
    cr.g.resize(m);
    cr.chebyshev_center.resize(n);
    cr.active_set.resize(n_active[i]);
  }
  using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  RowMajor buf;
  for (CriticalRegion& cr : law.regions) {
    buf.resize(cr.H.rows(), n);
    r.read(buf.data(), 8 * static_cast<std::size_t>(buf.size()), "H");
    cr.H = buf;
  }
  for (CriticalRegion& cr : law.regions) r.read(cr.k.data(), 8 * cr.k.size(), "k");
  for (CriticalRegion& cr : law.regions) {
    buf.resize(m, n);
    r.read(buf.data(), 8 * static_cast<std::size_t>(buf.size()), "F");
    cr.F = buf;
  }
  for (CriticalRegion& cr : law.regions) r.read(cr.g.data(), 8 * cr.g.size(), "g");
  for (CriticalRegion& cr : law.regions)
    r.read(cr.chebyshev_center.data(), 8 * cr.chebyshev_center.size(), "centres");
  for (CriticalRegion& cr : law.regions) r.read(&cr.chebyshev_radius, 8, "radii");
  std::vector<std::int32_t> active;
  for (std::uint64_t i = 0; i < n_regions; ++i) {
    CriticalRegion& cr = law.regions[i];
    active.resize(cr.active_set.size());
    r.read(active.data(), 4 * active.size(), "active sets");
    cr.active_set.assign(active.begin(), active.end());
  }
  validate_law(law, origin);
  return law;
}

}  // namespace plcbc
