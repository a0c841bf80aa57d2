#include "swarm/strategies/group_estimator.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "swarm/core/formation.hpp"
#include "swarm/core/information_dynamics.hpp"

namespace swarm::strategies {

const char* to_string(FilterKind f) { return f == FilterKind::Hinf ? "hinf" : "kalman"; }

std::optional<FilterKind> filter_kind_from_string(const std::string& s) {
  if (s == "kalman") return FilterKind::Kalman;
  if (s == "hinf") return FilterKind::Hinf;
  return std::nullopt;
}

GroupEstimator::GroupEstimator(GroupEstimatorParams p, msg::GroupId group, std::vector<msg::AgentId> members,
                               msg::AgentId estimator)
    : p_(p), group_(group), members_(std::move(members)), estimator_(estimator) {
  if (members_.size() < 3) throw std::invalid_argument("a 2D group needs at least 3 members ([z, grad z] observable)");
  if (!(p_.radius > 0) || !(p_.step > 0)) throw std::invalid_argument("formation radius and delta_1 must be > 0");
  if (!(p_.w > 0) || !(p_.v >= 0) || !(p_.p0 > 0)) throw std::invalid_argument("W, P0 must be > 0 and V >= 0");
  if (p_.filter == FilterKind::Hinf && !(p_.gamma > 0)) throw std::invalid_argument("gamma must be > 0");
  if (!(p_.formation_gain > 0 && p_.formation_gain <= 1)) throw std::invalid_argument("formation_gain in (0, 1]");
  last_.group_id = group_;
  last_.estimator_id = estimator_;
  last_.filter = to_string(p_.filter);
}

void GroupEstimator::make_filter(const State2& s, const Cov2& p) {
  if (p_.filter == FilterKind::Hinf)
    hinf_.emplace(s, p, p_.gamma, Cov2(p_.q * Cov2::Identity()));
  else
    kalman_.emplace(s, p);
}

const State2& GroupEstimator::state() const { return hinf_ ? hinf_->state() : kalman_->state(); }
const Cov2& GroupEstimator::covariance() const { return hinf_ ? hinf_->covariance() : kalman_->covariance(); }

Expected<msg::GroupEstimate> GroupEstimator::step(msg::Step k, const std::vector<msg::Measurement>& ms) {
  const int n = static_cast<int>(members_.size());
  Mat2X r(2, n);
  VecX y(n), wvar(n);
  for (int i = 0; i < n; ++i) {
    const auto it =
        std::find_if(ms.begin(), ms.end(), [&](const msg::Measurement& m) { return m.agent_id == members_[i]; });
    if (it == ms.end())
      return make_error(ErrorCode::NotObservable, "no measurement from member " + std::to_string(members_[i]));
    r.col(i) = it->position.head<2>();
    y[i] = it->value;
    wvar[i] = (p_.use_measured_variance && it->noise_variance > 0) ? it->noise_variance : p_.w;
  }
  const auto g = core::group_geometry<2>(r);
  const core::Model2::HessianVec hvec = core::Model2::HessianVec::Zero();
  if (!initialised_) {
    // Least squares on y = C s; the filter starts there with P0.
    const Eigen::Matrix3d ctc = g.c.transpose() * g.c;
    Eigen::LDLT<Eigen::Matrix3d> ldlt(ctc);
    State2 s0;
    if (ldlt.info() == Eigen::Success && std::abs(ctc.determinant()) > 1e-12 * std::pow(ctc.trace(), 3)) {
      s0 = ldlt.solve(g.c.transpose() * y);
    } else {
      s0 << y.mean(), 0.0, 0.0;
    }
    make_filter(s0, Cov2(p_.p0 * Cov2::Identity()));
    initialised_ = true;
  } else {
    const Vec2 dr = g.center - center_;
    const Cov2 a = core::transition_matrix<2>(dr);
    const State2 h = State2::Zero();
    const Cov2 v = p_.v * Cov2::Identity();
    if (hinf_)
      hinf_->predict(a, h, v);
    else
      kalman_->predict(a, h, v);
    const Status st = hinf_ ? hinf_->update(y, g.c, g.d, hvec, wvar) : kalman_->update(y, g.c, g.d, hvec, wvar);
    if (!st) {
      center_ = g.center;
      return st.error();
    }
  }
  center_ = g.center;
  const State2& s = state();
  const Vec2 grad = s.tail<2>();
  Vec2 next = center_;
  if (grad.norm() > 0) next -= p_.step * grad / grad.norm();  // eq. (53)

  // Jacobi formation step (eq. (37)-(41)).
  if (desired_jacobi_.cols() != n - 1) {
    const core::FormationController fc(core::regular_polygon(n, p_.radius, p_.phase), core::FormationGains{});
    desired_jacobi_ = fc.desired_jacobi();
  }
  MatX jac = core::to_jacobi(MatX(r));
  jac.col(0) = next;
  jac.rightCols(n - 1) += p_.formation_gain * (desired_jacobi_ - jac.rightCols(n - 1));
  const MatX targets = core::from_jacobi(jac);

  msg::GroupEstimate e;
  e.group_id = group_;
  e.step = k;
  e.estimator_id = estimator_;
  e.epoch = last_.epoch;
  e.center = Vec3(center_.x(), center_.y(), 0.0);
  e.value = s[0];
  e.gradient = Vec3(s[1], s[2], 0.0);
  e.state.assign(s.data(), s.data() + 3);
  const Cov2& pc = covariance();
  e.covariance.assign(pc.data(), pc.data() + 9);
  for (int i = 0; i < n; ++i)
    e.targets.push_back(msg::FormationTarget{members_[i], Vec3(targets(0, i), targets(1, i), 0.0)});
  e.filter = to_string(p_.filter);
  e.snr = last_.snr;
  last_ = e;
  return e;
}

Expected<GroupEstimator> GroupEstimator::import_state(const GroupEstimatorParams& p, const msg::GroupEstimate& e,
                                                      msg::AgentId new_estimator) {
  if (e.state.size() != 3 || e.covariance.size() != 9)
    return make_error(ErrorCode::InvalidArgument, "GroupEstimate has no 2D filter state (state 3, covariance 9)");
  const auto kind = filter_kind_from_string(e.filter);
  if (!kind || *kind != p.filter)
    return make_error(ErrorCode::InvalidArgument,
                      "GroupEstimate filter '" + e.filter + "' differs from the parameters'");
  std::vector<msg::AgentId> members;
  for (const auto& t : e.targets) members.push_back(t.agent_id);
  if (members.size() < 3) return make_error(ErrorCode::NotObservable, "GroupEstimate names fewer than 3 members");
  GroupEstimator g(p, e.group_id, members, new_estimator);
  const State2 s = Eigen::Map<const State2>(e.state.data());
  const Cov2 c = Eigen::Map<const Cov2>(e.covariance.data());
  g.make_filter(s, c);
  g.initialised_ = true;
  g.center_ = e.center.head<2>();
  g.last_ = e;
  g.last_.estimator_id = new_estimator;
  return g;
}

double GroupEstimator::predicted_reading(const msg::GroupEstimate& e, const Vec3& position) {
  return e.value + (position - e.center).head<2>().dot(e.gradient.head<2>());
}

std::optional<Vec3> GroupEstimator::target_of(const msg::GroupEstimate& e, msg::AgentId agent) {
  for (const auto& t : e.targets)
    if (t.agent_id == agent) return t.position;
  return std::nullopt;
}

}  // namespace swarm::strategies
