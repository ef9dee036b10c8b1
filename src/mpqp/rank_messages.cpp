#include "mpqp/rank_messages.h"

#include <cstdint>
#include <cstring>
#include <stdexcept>

namespace plcbc {
namespace {

template <class T>
void put(std::string& out, const T& v) {
  out.append(reinterpret_cast<const char*>(&v), sizeof v);
}

void put_matrix(std::string& out, const Eigen::MatrixXd& m) {
  put<std::int64_t>(out, m.rows());
  put<std::int64_t>(out, m.cols());
  out.append(reinterpret_cast<const char*>(m.data()), sizeof(double) * static_cast<std::size_t>(m.size()));
}

void put_vector(std::string& out, const Eigen::VectorXd& v) {
  put<std::int64_t>(out, v.size());
  out.append(reinterpret_cast<const char*>(v.data()), sizeof(double) * static_cast<std::size_t>(v.size()));
}

void put_ints(std::string& out, const std::vector<int>& v) {
  put<std::int64_t>(out, static_cast<std::int64_t>(v.size()));
  out.append(reinterpret_cast<const char*>(v.data()), sizeof(int) * v.size());
}

class Reader {
 public:
  explicit Reader(const std::string& bytes) : bytes_(bytes) {}
  bool done() const { return pos_ == bytes_.size(); }

  template <class T>
  T get() {
    T v;
    take(&v, sizeof v);
    return v;
  }
  std::int64_t count() {
    const auto n = get<std::int64_t>();
    if (n < 0 || static_cast<std::uint64_t>(n) > bytes_.size()) fail();
    return n;
  }
  Eigen::MatrixXd matrix() {
    const std::int64_t rows = count(), cols = count();
    Eigen::MatrixXd m(rows, cols);
    take(m.data(), sizeof(double) * static_cast<std::size_t>(m.size()));
    return m;
  }
  Eigen::VectorXd vector() {
    Eigen::VectorXd v(count());
    take(v.data(), sizeof(double) * static_cast<std::size_t>(v.size()));
    return v;
  }
  std::vector<int> ints() {
    std::vector<int> v(static_cast<std::size_t>(count()));
    take(v.data(), sizeof(int) * v.size());
    return v;
  }

 private:
  [[noreturn]] static void fail() { throw std::runtime_error("malformed message between ranks"); }
  void take(void* to, std::size_t n) {
    if (n > bytes_.size() - pos_) fail();
    if (n > 0) std::memcpy(to, bytes_.data() + pos_, n);
    pos_ += n;
  }
  const std::string& bytes_;
  std::size_t pos_ = 0;
};

}  // namespace

std::string write_mpqp(const MpQp& qp) {
  std::string out;
  put_matrix(out, qp.H);
  put_matrix(out, qp.F);
  put_vector(out, qp.f);
  put_matrix(out, qp.Y);
  put_matrix(out, qp.G);
  put_vector(out, qp.W);
  put_matrix(out, qp.E);
  put_vector(out, qp.theta_min);
  put_vector(out, qp.theta_max);
  put<std::int32_t>(out, qp.nx);
  put<std::int32_t>(out, qp.nu);
  put<std::int32_t>(out, qp.horizon);
  put<std::int64_t>(out, static_cast<std::int64_t>(qp.row_origin.size()));
  for (const MpQp::RowOrigin& o : qp.row_origin) {
    put<std::int32_t>(out, o.kind);
    put<std::int32_t>(out, o.step);
    put<std::int32_t>(out, o.component);
  }
  return out;
}

MpQp read_mpqp(const std::string& bytes) {
  Reader in(bytes);
  MpQp qp;
  qp.H = in.matrix();
  qp.F = in.matrix();
  qp.f = in.vector();
  qp.Y = in.matrix();
  qp.G = in.matrix();
  qp.W = in.vector();
  qp.E = in.matrix();
  qp.theta_min = in.vector();
  qp.theta_max = in.vector();
  qp.nx = in.get<std::int32_t>();
  qp.nu = in.get<std::int32_t>();
  qp.horizon = in.get<std::int32_t>();
  qp.row_origin.resize(static_cast<std::size_t>(in.count()));
  for (MpQp::RowOrigin& o : qp.row_origin) {
    o.kind = in.get<std::int32_t>();
    o.step = in.get<std::int32_t>();
    o.component = in.get<std::int32_t>();
  }
  if (!in.done()) throw std::runtime_error("malformed message between ranks");
  return qp;
}

void append_region(std::string& out, const CriticalRegion& r) {
  put_matrix(out, r.H);
  put_vector(out, r.k);
  put_matrix(out, r.F);
  put_vector(out, r.g);
  put_ints(out, r.active_set);
  put_vector(out, r.chebyshev_center);
  put<double>(out, r.chebyshev_radius);
}

void read_regions(const std::string& bytes, std::vector<CriticalRegion>& out) {
  Reader in(bytes);
  while (!in.done()) {
    CriticalRegion r;
    r.H = in.matrix();
    r.k = in.vector();
    r.F = in.matrix();
    r.g = in.vector();
    r.active_set = in.ints();
    r.chebyshev_center = in.vector();
    r.chebyshev_radius = in.get<double>();
    out.push_back(std::move(r));
  }
}

}  // namespace plcbc
