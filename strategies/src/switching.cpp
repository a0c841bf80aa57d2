#include "swarm/strategies/switching.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace swarm::strategies {

RazumikhinSwitch::RazumikhinSwitch(RazumikhinParams p) : p_(p) {
  if (p_.memory < 1) throw std::invalid_argument("Razumikhin memory r must be >= 1");
  if (p_.rho < 0 || p_.epsilon < 0) throw std::invalid_argument("rho and epsilon must be >= 0");
}

void RazumikhinSwitch::reset() {
  memory_.clear();
  armed_ = false;
}

bool RazumikhinSwitch::push(std::uint64_t, double y) {
  bool fire = false;
  if (armed_ && !memory_.empty()) {
    const double yk = memory_.back();
    const double dy = y - yk;
    // (2): the decrease is not fast enough.
    fire = p_.simplified ? dy >= 0.0 : dy > -p_.rho * yk + p_.rho * p_.z_min;
  }
  memory_.push_back(y);
  while (static_cast<int>(memory_.size()) > p_.memory + 1) memory_.pop_front();
  armed_ = false;
  // (1) for the new reading, once it has r readings before it (k >= r).
  if (static_cast<int>(memory_.size()) == p_.memory + 1) {
    const double yk = memory_.back();
    if (p_.simplified) {
      const double prev_max = *std::max_element(memory_.begin(), memory_.end() - 1);
      armed_ = yk > prev_max;
    } else {
      const double ybar = *std::max_element(memory_.begin(), memory_.end());
      armed_ = (1.0 + p_.epsilon) * yk >= ybar + p_.epsilon * p_.z_min;
    }
  }
  return fire;
}

SnrBackSwitch::SnrBackSwitch(SnrParams p) : p_(p) {
  if (p_.memory < 0 || p_.r_c < 0) throw std::invalid_argument("SNR memories must be >= 0");
  if (!(p_.mu > 0)) throw std::invalid_argument("mu must be > 0");
}

void SnrBackSwitch::start(std::uint64_t t_s) {
  t_s_ = t_s;
  windows_.clear();
  beta_.reset();
  reference_.reset();
}

double SnrBackSwitch::member_snr_db(const std::vector<std::pair<double, double>>& window, double floor,
                                    bool as_printed) {
  double sum = 0.0, signal = 0.0, noise = 0.0;
  for (const auto& [y, yhat] : window) {
    const double e = y - yhat;
    sum += yhat * yhat / std::max(e * e, floor);  // eq. (99)
    signal += yhat * yhat;
    noise += e * e;
  }
  if (!as_printed) sum = signal / std::max(noise, floor);
  return 10.0 * std::log10(std::max(sum, floor));
}

bool SnrBackSwitch::push(std::uint64_t k, const std::vector<SnrSample>& members) {
  if (members.empty()) return false;
  double total = 0.0;
  for (const auto& m : members) {
    auto& w = windows_[m.agent];
    w.emplace_back(m.y, m.yhat);
    if (const auto keep = static_cast<std::size_t>(p_.memory + 1); w.size() > keep)
      w.erase(w.begin(), w.end() - static_cast<std::ptrdiff_t>(keep));
    total += member_snr_db(w, p_.floor, p_.as_printed);
  }
  beta_ = total / static_cast<double>(members.size());
  const std::uint64_t ref_step = t_s_ + static_cast<std::uint64_t>(p_.r_c);
  if (k == ref_step || (k > ref_step && !reference_)) reference_ = beta_;
  return k > ref_step && reference_ && *beta_ > p_.mu * *reference_;
}

}  // namespace swarm::strategies
