#pragma once
// Switching between individual and cooperative exploration (thesis Ch. VI).
//
// RazumikhinSwitch (Alg. 6.1.4, Prop. 6.1.3): fed the agent's own readings y_0, y_1, ... one per
// step. When reading y_{k+1} arrives it checks, for the previous reading y_k,
//   (1) (1 + eps) y_k >= ybar_k + eps z_min,  ybar_k = max_{s in [-r, 0]} y_{k+s}  (y_k included)
//   (2) y_{k+1} - y_k > -rho y_k + rho z_min
// and asks for cooperation when both hold. It checks only once the memory is full (k >= r).
// The simplified form of Sec. 6.3.1 (rho = eps = 0, `simplified`): (1) y_k > max of the r
// readings before it, (2) y_{k+1} - y_k >= 0 (the negation of "y_{k+1} - p_k < 0").
//
// SnrBackSwitch (eq. (99)-(100), Alg. 6.2.1): fed, per step of cooperation, every member's reading
// y_i and the group's prediction yhat_i = z(r_c) + (r_i - r_c)^T grad z(r_c) (eq. (100),
// GroupEstimator::predicted_reading()). Use the estimate published at the PREVIOUS step at the
// member's new position (the prediction before the reading): with N = n + 1 members the
// posterior fits the readings exactly, and with a small W nearly so, which makes the SNR meaningless. beta_{i,k} = 10
// log10 sum_{xi=0}^{r} yhat^2 / (y - yhat)^2 over the last r + 1 steps (the window may be shorter at the start), bar
// beta_k = mean over members. The reference is bar beta at step T_s + r_c; for k > T_s + r_c the group switches back
// when bar beta_k > mu * bar beta_{T_s + r_c} (see SnrParams::as_printed for the form of beta). Every member can run
// it: it only needs what every member receives (the members' measurements and the GroupEstimate), so no state is lost
// on takeover.
#include <cstdint>
#include <deque>
#include <map>
#include <optional>
#include <vector>

namespace swarm::strategies {

struct RazumikhinParams {
  int memory = 20;         // r
  double rho = 0.0;        // rho of (97); 0 with eps = 0 and simplified = true is Sec. 6.3.1
  double epsilon = 0.0;    // eps of (98)
  double z_min = 0.0;      // lower bound of the field (0 for the shipped fields)
  bool simplified = true;  // Sec. 6.3.1: strict y_k > max(previous r), switch if y_{k+1} >= y_k
};

class RazumikhinSwitch {
 public:
  explicit RazumikhinSwitch(RazumikhinParams p = {});
  // Feed the reading of step `step` (steps must increase). Returns true when this reading
  // completes the switching condition (the agent asks for cooperation at this step).
  bool push(std::uint64_t step, double y);
  // Forget the memory (e.g. when the agent returns to individual exploration).
  void reset();
  const RazumikhinParams& params() const { return p_; }
  // Whether condition (1) held for the last reading (the next one decides).
  bool armed() const { return armed_; }
  std::size_t readings() const { return memory_.size(); }

 private:
  RazumikhinParams p_;
  std::deque<double> memory_;  // y_{k-r} .. y_k, newest last
  bool armed_ = false;
};

struct SnrParams {
  int memory = 20;       // r of eq. (99): window of r + 1 readings per member
  int r_c = 20;          // memory of the super-agent: the reference is taken at T_s + r_c
  double mu = 1.3;       // Alg. 6.2.1
  double floor = 1e-12;  // smallest squared residual (a perfect prediction would divide by 0)
  // Erratum-style choice: eq. (99) as printed sums per-step ratios yhat^2 / (y - yhat)^2, whose
  // mean is infinite for noise with a density at 0 (one lucky near-zero residual dominates the
  // window). The default is the ratio of the sums, sum yhat^2 / sum (y - yhat)^2 (the usual SNR
  // over the window); as_printed = true gives eq. (99) exactly.
  bool as_printed = false;
};

struct SnrSample {
  std::uint32_t agent = 0;  // member id
  double y = 0.0;           // its reading at this step
  double yhat = 0.0;        // eq. (100) at its position
};

class SnrBackSwitch {
 public:
  explicit SnrBackSwitch(SnrParams p = {});
  // Cooperation starts at step T_s (clears everything).
  void start(std::uint64_t t_s);
  // One step k >= T_s of cooperation. Returns true when the group should switch back at k.
  bool push(std::uint64_t k, const std::vector<SnrSample>& members);
  std::optional<double> beta() const { return beta_; }            // bar beta_k of the last push
  std::optional<double> reference() const { return reference_; }  // bar beta_{T_s + r_c}
  std::uint64_t start_step() const { return t_s_; }
  const SnrParams& params() const { return p_; }

  // beta_{i,k} of eq. (99) for one member's window of (y, yhat).
  static double member_snr_db(const std::vector<std::pair<double, double>>& window, double floor,
                              bool as_printed = true);

 private:
  SnrParams p_;
  std::uint64_t t_s_ = 0;
  std::map<std::uint32_t, std::vector<std::pair<double, double>>> windows_;  // oldest first
  std::optional<double> beta_, reference_;
};

}  // namespace swarm::strategies
