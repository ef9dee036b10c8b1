#include "pwa/law_binary.h"

#include <cstdint>
#include <cstring>
#include <limits>
#include <nlohmann/json.hpp>

#include "common/errors.h"
#include "pwa/law_io.h"

namespace plcbc {

namespace {

static_assert(sizeof(double) == 8 && std::numeric_limits<double>::is_iec559, "IEEE doubles");
constexpr std::size_t kHeaderBytes = 48;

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

class Reader {
 public:
  Reader(const char* data, std::size_t size, const std::string& origin)
      : data_(data), size_(size), origin_(origin) {}
  template <class T>
  T get(const char* what) {
    T v;
    read(&v, sizeof v, what);
    return v;
  }
  void read(void* dst, std::size_t n, const char* what) {
    if (n > size_ - pos_)
      throw InputError(origin_ + ": truncated binary law (while reading " + what + ")");
    std::memcpy(dst, data_ + pos_, n);
    pos_ += n;
  }
  void align8() { pos_ = std::min(size_, (pos_ + 7) / 8 * 8); }
  std::size_t remaining() const { return size_ - pos_; }

 private:
  const char* data_;
  std::size_t size_, pos_ = 0;
  const std::string& origin_;
};

}  // namespace

bool is_binary_law(const std::string& bytes) {
  return bytes.size() >= sizeof kLawBinaryMagic &&
         std::memcmp(bytes.data(), kLawBinaryMagic, sizeof kLawBinaryMagic) == 0;
}

std::string law_to_binary(const PwaLaw& law) {
  if (!little_endian()) throw std::logic_error("binary law files are little-endian only");
  const std::uint32_t nx = static_cast<std::uint32_t>(law.nx());
  const std::uint32_t nv = static_cast<std::uint32_t>(law.problem.horizon * law.nu());
  Writer p;
  const std::string meta =
      nlohmann::json{{"problem", problem_to_json(law.problem)},
                     {"solver", law_to_json(PwaLaw{law.problem, {}, law.info})["solver"]}}
          .dump();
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

  Writer h;
  h.append(kLawBinaryMagic, sizeof kLawBinaryMagic);
  h.put(static_cast<std::uint32_t>(kLawBinaryVersion));
  h.put(static_cast<std::uint32_t>(kHeaderBytes));
  h.put(static_cast<std::uint64_t>(p.out.size()));
  h.put(checksum(p.out.data(), p.out.size()));
  h.put(static_cast<std::uint64_t>(law.regions.size()));
  h.put(nx);
  h.put(nv);
  return h.out + p.out;
}

PwaLaw law_from_binary(const std::string& bytes, const std::string& origin) {
  if (!little_endian()) throw std::logic_error("binary law files are little-endian only");
  if (!is_binary_law(bytes)) throw InputError(origin + ": not a binary plcbc law (wrong magic)");
  if (bytes.size() < kHeaderBytes)
    throw InputError(origin + ": truncated binary law (header of " + std::to_string(bytes.size()) +
                     " bytes, expected " + std::to_string(kHeaderBytes) + ")");
  Reader hr(bytes.data(), kHeaderBytes, origin);
  char magic[8];
  hr.read(magic, 8, "magic");
  const auto version = hr.get<std::uint32_t>("version");
  if (version != kLawBinaryVersion)
    throw InputError(origin + ": binary law version " + std::to_string(version) +
                     ", this program reads version " + std::to_string(kLawBinaryVersion));
  const auto header_bytes = hr.get<std::uint32_t>("header size");
  const auto payload_bytes = hr.get<std::uint64_t>("payload size");
  const auto sum = hr.get<std::uint64_t>("checksum");
  const auto n_regions = hr.get<std::uint64_t>("region count");
  const auto nx = hr.get<std::uint32_t>("nx");
  const auto nv = hr.get<std::uint32_t>("n_vars");
  if (header_bytes != kHeaderBytes)
    throw InputError(origin + ": binary law header size " + std::to_string(header_bytes) +
                     ", expected " + std::to_string(kHeaderBytes));
  if (payload_bytes != bytes.size() - kHeaderBytes)
    throw InputError(origin + ": binary law is " + std::to_string(bytes.size()) +
                     " bytes, its header announces " + std::to_string(kHeaderBytes) + " + " +
                     std::to_string(payload_bytes) + " (truncated or extended file)");
  const char* payload = bytes.data() + kHeaderBytes;
  if (checksum(payload, payload_bytes) != sum)
    throw InputError(origin + ": binary law checksum mismatch (corrupted file)");

  Reader r(payload, payload_bytes, origin);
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
  if (static_cast<int>(nx) != law.problem.nx() ||
      static_cast<int>(nv) != law.problem.horizon * law.problem.nu())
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
  if (total_rows > payload_bytes || total_active > payload_bytes ||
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
  for (std::uint64_t i = 0; i < n_regions; ++i) {
    CriticalRegion& cr = law.regions[i];
    for (int& a : cr.active_set) a = r.get<std::int32_t>("active sets");
    if (!cr.H.allFinite() || !cr.F.allFinite() || !cr.g.allFinite())
      throw InputError(origin + ": region " + std::to_string(i) + ": H, F and g must be finite");
  }
  return law;
}

}  // namespace plcbc
