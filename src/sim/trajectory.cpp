#include "smclab/sim/trajectory.hpp"

#include <charconv>

namespace smclab::sim {

void Trajectory::Reserve(std::size_t n) {
  t.reserve(n);
  for (auto* v : {&q, &qd, &q_ref, &qd_ref, &tau, &s, &tau_d, &w_norm}) v->reserve(n);
  m.reserve(n);
}

namespace {
void Put(std::string* out, double x) {
  char buf[32];
  auto [p, ec] = std::to_chars(buf, buf + sizeof buf, x);
  out->append(buf, p);
}
void Put2(std::string* out, const Vec2& v) {
  out->push_back(',');
  Put(out, v[0]);
  out->push_back(',');
  Put(out, v[1]);
}
}  // namespace

std::string Trajectory::ToCsv() const {
  std::string out =
      "t,q1,q2,qd1,qd2,dq1,dq2,dqd1,dqd2,e1,e2,tau1,tau2,s1,s2,taud1,taud2,m1,m2,W1,W2\n";
  out.reserve(out.size() + size() * 260);
  for (std::size_t k = 0; k < size(); ++k) {
    Put(&out, t[k]);
    Put2(&out, q[k]);
    Put2(&out, q_ref[k]);
    Put2(&out, qd[k]);
    Put2(&out, qd_ref[k]);
    Put2(&out, e(k));
    Put2(&out, tau[k]);
    Put2(&out, s[k]);
    Put2(&out, tau_d[k]);
    Put2(&out, Vec2(m[k].m1, m[k].m2));
    Put2(&out, w_norm[k]);
    out.push_back('\n');
  }
  return out;
}

}  // namespace smclab::sim
