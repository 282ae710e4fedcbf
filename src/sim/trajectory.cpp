#include "smclab/sim/trajectory.hpp"

#include <array>
#include <charconv>

namespace smclab::sim {

void Trajectory::Reserve(std::size_t n) {
  t.reserve(n);
  for (auto* v : {&q, &qd, &q_ref, &qd_ref, &tau, &s, &tau_d, &w_norm}) v->reserve(n);
  m.reserve(n);
}

namespace {

constexpr const char* kCsvHeader =
    "t,q1,q2,qd1,qd2,dq1,dq2,dqd1,dqd2,e1,e2,tau1,tau2,s1,s2,taud1,taud2,m1,m2,W1,W2\n";

/// Shortest round-trip form (std::to_chars), at most 24 characters for a double.
char* Put(char* p, double x) { return std::to_chars(p, p + 32, x).ptr; }
char* Put2(char* p, const Vec2& v) {
  *p++ = ',';
  p = Put(p, v[0]);
  *p++ = ',';
  return Put(p, v[1]);
}

/// Row k into buf (21 numbers: at most 21·25 characters), returns its end.
char* FormatRow(const Trajectory& tr, std::size_t k, char* p) {
  p = Put(p, tr.t[k]);
  p = Put2(p, tr.q[k]);
  p = Put2(p, tr.q_ref[k]);
  p = Put2(p, tr.qd[k]);
  p = Put2(p, tr.qd_ref[k]);
  p = Put2(p, tr.e(k));
  p = Put2(p, tr.tau[k]);
  p = Put2(p, tr.s[k]);
  p = Put2(p, tr.tau_d[k]);
  p = Put2(p, Vec2(tr.m[k].m1, tr.m[k].m2));
  p = Put2(p, tr.w_norm[k]);
  *p++ = '\n';
  return p;
}

class StringSink final : public core::OutputSink {
 public:
  explicit StringSink(std::string* out) : out_(out) {}
  void Write(const char* data, std::size_t size) override { out_->append(data, size); }

 private:
  std::string* out_;
};

}  // namespace

void Trajectory::WriteCsv(core::OutputSink& out) const {
  out.Write(kCsvHeader);
  std::array<char, 1024> row;
  for (std::size_t k = 0; k < size(); ++k) {
    const char* end = FormatRow(*this, k, row.data());
    out.Write(row.data(), static_cast<std::size_t>(end - row.data()));
  }
}

std::string Trajectory::ToCsv() const {
  std::string out;
  out.reserve(100 + size() * 260);
  StringSink sink(&out);
  WriteCsv(sink);
  return out;
}

}  // namespace smclab::sim
