#include "swarm/analyze/analyze.hpp"

#include <cmath>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "swarm/core/explorability.hpp"
#include "swarm/core/feasibility.hpp"
#include "swarm/core/formation.hpp"
#include "swarm/core/nmin.hpp"

namespace swarm::analyze {
namespace {

using nlohmann::json;
namespace core = swarm::core;

// A bad argument: the message names the flag. Thrown inside a callback, turned into exit 2.
struct BadArgument {
  std::string message;
};

std::string num(double x) {
  std::ostringstream o;
  o.precision(10);
  o << x;
  return o.str();
}

double need(const std::optional<double>& v, const char* flag) {
  if (!v) throw BadArgument{std::string(flag) + " is required"};
  if (!std::isfinite(*v)) throw BadArgument{std::string(flag) + " must be a finite number"};
  return *v;
}
double need_positive(const std::optional<double>& v, const char* flag) {
  const double x = need(v, flag);
  if (!(x > 0.0)) throw BadArgument{std::string(flag) + " must be > 0 (got " + num(x) + ")"};
  return x;
}
double need_nonnegative(const std::optional<double>& v, const char* flag) {
  const double x = need(v, flag);
  if (x < 0.0) throw BadArgument{std::string(flag) + " must be >= 0 (got " + num(x) + ")"};
  return x;
}
double need_probability(const std::optional<double>& v, const char* flag) {
  const double x = need(v, flag);
  if (!(x > 0.0 && x < 1.0)) throw BadArgument{std::string(flag) + " must be in (0, 1) (got " + num(x) + ")"};
  return x;
}
int need_agents(const std::optional<int>& n, const char* flag, int min_for_geometry) {
  if (!n) throw BadArgument{std::string(flag) + " is required"};
  if (*n < 1) throw BadArgument{std::string(flag) + " must be >= 1 (got " + std::to_string(*n) + ")"};
  if (*n < min_for_geometry)
    throw BadArgument{std::string(flag) + " must be >= " + std::to_string(min_for_geometry) +
                      ": fewer agents on a circle cannot observe [z, grad z] (got " + std::to_string(*n) + ")"};
  if (*n > 100000) throw BadArgument{std::string(flag) + " must be <= 100000"};
  return *n;
}

json to_json(const VecX& v) {
  json a = json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(v(i));
  return a;
}

std::string fmt(const VecX& v) {
  std::ostringstream o;
  o.precision(10);
  o << "[";
  for (Eigen::Index i = 0; i < v.size(); ++i) o << (i ? ", " : "") << v(i);
  o << "]";
  return o.str();
}

// Runs `body` (which prints its output) with uniform error handling.
template <typename F>
void guarded(int& exit_code, F&& body) {
  try {
    body();
    exit_code = 0;
  } catch (const BadArgument& e) {
    std::cerr << "swarm analyze: error: " << e.message << "\n";
    exit_code = 2;
  }
}

void emit(bool as_json, const json& j, const std::string& text) {
  if (as_json)
    std::cout << j.dump(2) << "\n";
  else
    std::cout << text;
}

// ---------------------------------------------------------------- explorability
struct ExplorabilityOpts {
  std::optional<double> sigma, epsilon, step, gradient, p;
  bool json = false;
};

void run_explorability(const ExplorabilityOpts& o) {
  const double sigma = need_nonnegative(o.sigma, "--sigma");
  const double eps = need_positive(o.epsilon, "--epsilon");
  const double step = need_positive(o.step, "--step");
  const double grad = need_nonnegative(o.gradient, "--gradient");
  std::optional<double> p;
  if (o.p) p = need_probability(o.p, "--p");
  const double dz = step * grad;
  json j{{"command", "explorability"},
         {"inputs", {{"sigma", sigma}, {"epsilon", eps}, {"step", step}, {"gradient", grad}}},
         {"delta_z", dz},
         {"p_sup_seeking", core::p_sup_gradient(step, grad, eps, sigma)},
         {"p_sup_strolling", core::p_sup_level_curve(eps, sigma)},
         {"false_walk_seeking", core::false_walk_seeking(dz, eps, sigma)},
         {"false_walk_strolling", core::false_walk_strolling(0.0, eps, sigma)},
         {"equations",
          {{"p_sup_seeking", "Prop. 3.2.5 (1): erf((step |grad z| - eps) / (2 sigma)), gradient step"},
           {"p_sup_strolling", "Prop. 3.2.5 (2): 2 erf(eps / (2 sigma)) - 1, level-curve step"},
           {"false_walk_seeking", "Def. 3.1.3 with eq. (3): Pr(y(r) <= y(r0) + eps), dz = step |grad z|"},
           {"false_walk_strolling", "Def. 3.1.3 with eq. (4): Pr(|y(r) - y(r0)| > eps), dz = 0"}}},
         {"variant", "exact (Gaussian noise, Sec. 3.2)"}};
  std::ostringstream t;
  t.precision(10);
  t << "Explorability (thesis Ch. III, Gaussian noise), dz = step * gradient = " << dz << "\n"
    << "  p_sup seeking   (Prop. 3.2.5 (1), gradient step):   " << j["p_sup_seeking"].get<double>() << "\n"
    << "  p_sup strolling (Prop. 3.2.5 (2), level-curve step): " << j["p_sup_strolling"].get<double>() << "\n"
    << "  Pr(false walk) seeking   (Def. 3.1.3, eq. (3)): " << j["false_walk_seeking"].get<double>() << "\n"
    << "  Pr(false walk) strolling (Def. 3.1.3, eq. (4)): " << j["false_walk_strolling"].get<double>() << "\n";
  if (p) {
    json inv;
    auto put = [&](const char* key, const Expected<double>& v, const char* eq) {
      inv[key] = v ? json(*v) : json(nullptr);
      t << "  " << key << " (" << eq << ") for p = " << *p << ": " << (v ? num(*v) : v.error().message) << "\n";
    };
    put("max_sigma_seeking", core::max_sigma_seeking(dz, eps, *p), "eq. (5)");
    put("max_sigma_strolling", core::max_sigma_strolling(0.0, eps, *p), "eq. (6), dz = 0");
    put("min_step_seeking", core::min_step_seeking(grad, eps, sigma, *p), "Prop. 3.2.5 (1) inverted");
    put("min_epsilon_strolling", core::min_resolution_strolling(sigma, *p), "Prop. 3.2.5 (2) inverted");
    inv["p"] = *p;
    j["inverse"] = inv;
  }
  emit(o.json, j, t.str());
}

// ---------------------------------------------------------------- nmin
struct NminOpts {
  std::optional<double> sigma, delta, step, gradient, p, epsilon, m, radius;
  std::string variant = "exact";
  int dims = 2;
  bool curvature = false;
  bool json = false;
};

void run_nmin(const NminOpts& o) {
  core::NminInput in;
  in.sigma = need_nonnegative(o.sigma, "--sigma");
  in.p = need_probability(o.p, "--p");
  in.epsilon = need_nonnegative(o.epsilon, "--epsilon");
  in.m = need_positive(o.m, "--m");
  if (o.variant == "thesis")
    in.variant = core::NminVariant::Thesis;
  else if (o.variant == "exact")
    in.variant = core::NminVariant::Exact;
  else
    throw BadArgument{"--variant must be 'thesis' or 'exact' (got '" + o.variant + "')"};
  if (o.dims != 2 && o.dims != 3) throw BadArgument{"--dims must be 2 or 3 (got " + std::to_string(o.dims) + ")"};
  in.dims = o.dims;
  in.require_curvature = o.curvature;
  if (o.radius) in.radius = need_positive(o.radius, "--radius");
  std::string dz_source;
  if (o.delta) {
    if (o.step || o.gradient)
      throw BadArgument{"--delta excludes --step/--gradient (give the field change, or step and gradient)"};
    in.delta_z = need_nonnegative(o.delta, "--delta");
    dz_source = "--delta: |z(r_k+1) - z(r_k)| as given";
  } else if (o.step || o.gradient) {
    in.delta_z = core::delta_z_estimate(need_positive(o.step, "--step"), need_nonnegative(o.gradient, "--gradient"));
    dz_source = "--step * --gradient: step size times the estimated gradient norm";
  } else {
    throw BadArgument{
        "--delta (the field change |z(r_k+1) - z(r_k)| of one step) is required, or --step and --gradient"};
  }
  auto r = core::compute_nmin(in);
  json j{{"command", "nmin"},
         {"variant", core::to_string(in.variant)},
         {"inputs",
          {{"sigma", in.sigma},
           {"delta_z", in.delta_z},
           {"p", in.p},
           {"epsilon", in.epsilon},
           {"m", in.m},
           {"dims", in.dims}}},
         {"delta_z_source", dz_source}};
  std::ostringstream t;
  t.precision(10);
  if (!r) {
    if (r.error().code == ErrorCode::InvalidArgument) throw BadArgument{r.error().message};
    j["feasible"] = false;
    j["n_min"] = nullptr;
    j["bound"] = nullptr;
    j["clamped"] = false;
    j["reason"] = r.error().message;
    j["equation"] =
        in.variant == core::NminVariant::Thesis ? "eq. (47) as printed" : "exact (eq. (43) corrected, eq. (5))";
    t << "N_min (" << core::to_string(in.variant)
      << " variant): no group size makes this step coherent: " << r.error().message << "\n";
    emit(o.json, j, t.str());
    return;
  }
  j["feasible"] = true;
  j["n_min"] = r->n_min;
  j["bound"] = r->bound;
  j["clamped"] = r->clamped;
  j["n_unclamped"] = r->n_unclamped;
  j["observable_min"] = r->observable_min;
  j["clamp_reason"] = r->clamp_reason;
  j["equation"] = r->equation;
  if (!r->warning.empty()) j["warning"] = r->warning;
  if (in.variant == core::NminVariant::Exact) {
    j["sigma_filtered_required"] = r->sigma_eff_required;
    j["p1_closed_form"] = r->p1_closed_form;
    j["p1_numerical"] = r->p1_numerical;
  }
  t << "N_min, " << core::to_string(in.variant) << " variant: " << r->equation << "\n"
    << "  delta_z = " << in.delta_z << " (" << dz_source << ")\n"
    << "  bound: N > " << r->bound << "  ->  N_min = " << r->n_min;
  if (r->clamped) t << " (clamped from " << r->n_unclamped << ": " << r->clamp_reason << ")";
  t << "\n";
  if (in.variant == core::NminVariant::Exact)
    t << "  filtered variance of z at N_min: closed form " << r->p1_closed_form << ", numerical Riccati "
      << r->p1_numerical << " (required < " << r->sigma_eff_required * r->sigma_eff_required << ")\n";
  if (!r->warning.empty()) t << "  warning: " << r->warning << "\n";
  emit(o.json, j, t.str());
}

// ---------------------------------------------------------------- hinf
struct HinfOpts {
  std::optional<int> agents;
  std::optional<double> radius, q, w, v, gamma;
  bool json = false;
};

void run_hinf(const HinfOpts& o) {
  const int n = need_agents(o.agents, "--agents", 3);
  const double a = need_positive(o.radius, "--radius");
  const double q = need_nonnegative(o.q, "--q");
  const double w = need_positive(o.w, "--w");
  const double v = need_positive(o.v, "--v");
  std::optional<double> gamma;
  if (o.gamma) gamma = need_positive(o.gamma, "--gamma");
  const MatX offsets = core::regular_polygon(n, a);
  const MatX c = core::observation_matrix_from_offsets(offsets);
  const MatX eye3 = MatX::Identity(3, 3);
  const double g31 = *core::gamma_bound_symmetric(n, a, q, w);
  auto g23 = core::gamma_bound_arbitrary(offsets, q, w);
  const MatX p0 = 0.5 * v * eye3;
  auto gexact = core::gamma_threshold(eye3, c, q * eye3, v * eye3, w * MatX::Identity(n, n), p0);
  const double gused = gamma ? *gamma : 2.0 * std::max(g31, 1e-12);
  auto ps = core::hinf_steady_state_symmetric(n, a, q, v, w, gused);
  const auto rec = core::hinf_riccati(eye3, c, q * eye3, v * eye3, w * MatX::Identity(n, n), gused, p0);
  json j{{"command", "hinf"},
         {"variant", "exact (corrected second moment a^2 N / 2)"},
         {"inputs", {{"agents", n}, {"radius", a}, {"q", q}, {"w", w}, {"v", v}}},
         {"gamma_sufficient", g31},
         {"gamma_sufficient_eq23", g23 ? json(*g23) : json(nullptr)},
         {"gamma_exact", gexact ? json(*gexact) : json(nullptr)},
         {"gamma", gused},
         {"gamma_given", gamma.has_value()},
         {"feasible", rec.feasible},
         {"p_steady", ps ? to_json(*ps) : json(nullptr)},
         {"p_steady_numerical", rec.feasible ? to_json(rec.p.diagonal()) : json(nullptr)},
         {"equations",
          {{"gamma_sufficient", "eq. (31) corrected: gamma^2 > max(q w / N, 2 q w / (a^2 N))"},
           {"gamma_sufficient_eq23", "eq. (23): diagonal dominance of X^-1 (eq. (26)-(30))"},
           {"gamma_exact", "bisection on gamma running eq. (16)-(19) to convergence from P0 = v I / 2"},
           {"p_steady", "eq. (32) corrected (a^2 for a), at gamma"},
           {"feasible", "eq. (16)-(19) at gamma: S_k > 0 at every step and P_k converges"}}}};
  std::ostringstream t;
  t.precision(10);
  t << "Cooperative H-infinity filter, " << n << " agents on a circle of radius " << a << ", A = I, Q = " << q
    << " I, W = " << w << " I, V = " << v << " I\n"
    << "  gamma sufficient (eq. (31), corrected a^2 N / 2): " << g31 << "\n"
    << "  gamma sufficient (eq. (23), diagonal dominance):  " << (g23 ? num(*g23) : g23.error().message) << "\n"
    << "  gamma exact (bisection on eq. (16)-(19)):         " << (gexact ? num(*gexact) : gexact.error().message)
    << "\n"
    << "  at gamma = " << gused << (gamma ? "" : " (not given: 2 x gamma sufficient)") << ": "
    << (rec.feasible ? "feasible" : "NOT feasible") << "\n";
  if (ps) t << "  P^s diagonal (eq. (32), corrected): " << fmt(*ps) << "\n";
  if (rec.feasible) t << "  P^s diagonal (numerical Riccati):   " << fmt(rec.p.diagonal()) << "\n";
  emit(o.json, j, t.str());
}

// ---------------------------------------------------------------- kalman
struct KalmanOpts {
  std::optional<int> agents;
  std::optional<double> radius, sigma_v, sigma_w;
  bool json = false;
};

void run_kalman(const KalmanOpts& o) {
  const int n = need_agents(o.agents, "--agents", 3);
  const double a = need_positive(o.radius, "--radius");
  const double sv = need_positive(o.sigma_v, "--sigma-v");
  const double sw = need_positive(o.sigma_w, "--sigma-w");
  const auto cf = *core::kalman_steady_state_symmetric(n, a, sv, sw);
  const MatX c = core::observation_matrix_from_offsets(core::regular_polygon(n, a));
  auto num = core::kalman_steady_state(MatX::Identity(3, 3), c, sv * sv * MatX::Identity(3, 3),
                                       sw * sw * MatX::Identity(n, n));
  const VecX printed = core::kalman_posterior_as_printed(n, a, sv, sw);
  json j{
      {"command", "kalman"},
      {"variant", "exact (eq. (43) corrected)"},
      {"inputs", {{"agents", n}, {"radius", a}, {"sigma_v", sv}, {"sigma_w", sw}}},
      {"posterior_variance",
       {{"closed_form", to_json(cf.posterior)},
        {"numerical", num ? to_json(num->posterior.diagonal()) : json(nullptr)}}},
      {"prior_variance",
       {{"closed_form", to_json(cf.prior)}, {"numerical", num ? to_json(num->prior.diagonal()) : json(nullptr)}}},
      {"posterior_variance_as_printed", to_json(printed)},
      {"riccati_iterations", num ? json(num->iterations) : json(nullptr)},
      {"equations",
       {{"closed_form",
         "eq. (43) corrected: P(+) = -s2^2/2 + (s2/2) sqrt(s2^2 + 4 s3^2/N) for z, s3^2 -> 2 s3^2/a^2 for grad z; P(-) = P(+) + s2^2"},
        {"numerical", "eq. (42) iterated to its fixed point"},
        {"posterior_variance_as_printed", "eq. (43) exactly as printed (s3^2 under the first root), for comparison"}}}};
  std::ostringstream t;
  t.precision(10);
  t << "Cooperative Kalman filter steady state, " << n << " agents on a circle of radius " << a
    << ", A = I, sigma_v = " << sv << ", sigma_w = " << sw << "\n"
    << "  posterior variance [z, dz/dx, dz/dy] (eq. (43) corrected): " << fmt(cf.posterior) << "\n"
    << "  posterior variance (numerical Riccati of eq. (42)):         "
    << (num ? fmt(num->posterior.diagonal()) : num.error().message) << "\n"
    << "  prior variance (closed form):                                " << fmt(cf.prior) << "\n"
    << "  prior variance (numerical):                                  "
    << (num ? fmt(num->prior.diagonal()) : num.error().message) << "\n"
    << "  eq. (43) as printed (for comparison):                        " << fmt(printed) << "\n";
  emit(o.json, j, t.str());
}

}  // namespace

void register_commands(CLI::App& parent, int& exit_code) {
  CLI::App* analyze = parent.add_subcommand("analyze", "Analysis formulas of the thesis (Ch. III-IV)");
  analyze->require_subcommand(1);

  {
    auto o = std::make_shared<ExplorabilityOpts>();
    CLI::App* s = analyze->add_subcommand("explorability", "p_sup and false-walk probabilities of a step (Ch. III)");
    s->add_option("--sigma", o->sigma, "reading-noise standard deviation sigma");
    s->add_option("--epsilon", o->epsilon, "resolution epsilon");
    s->add_option("--step", o->step, "step size delta_1");
    s->add_option("--gradient", o->gradient, "field gradient norm |grad z| along the step");
    s->add_option("--p", o->p, "optional wanted p: also answer the inverse questions");
    s->add_flag("--json", o->json, "print one JSON object");
    s->callback([o, &exit_code] { guarded(exit_code, [&] { run_explorability(*o); }); });
  }
  {
    auto o = std::make_shared<NminOpts>();
    CLI::App* s = analyze->add_subcommand("nmin", "minimum group size N_min (eq. (44)-(47), Alg. 4.4.4)");
    s->add_option("--sigma", o->sigma, "reading-noise standard deviation sigma_3 (estimate)");
    s->add_option("--delta", o->delta, "field change of one step |z(r_k+1) - z(r_k)| (estimate)");
    s->add_option("--step", o->step, "step size (with --gradient instead of --delta)");
    s->add_option("--gradient", o->gradient, "estimated gradient norm (with --step instead of --delta)");
    s->add_option("--p", o->p, "wanted explorable probability p in (0, 1)");
    s->add_option("--epsilon", o->epsilon, "resolution epsilon");
    s->add_option("--m", o->m, "m of Lemma 4.4.2: sigma_2 = sigma_3 / m");
    s->add_option("--variant", o->variant, "thesis (eq. (47) as printed) or exact (default)");
    s->add_option("--dims", o->dims, "2 or 3 (default 2)");
    s->add_option("--radius", o->radius, "formation radius for the numerical check (default 1)");
    s->add_flag("--curvature", o->curvature, "3D: the group also estimates curvature (Ch. VII: N >= 6, not 7)");
    s->add_flag("--json", o->json, "print one JSON object");
    s->callback([o, &exit_code] { guarded(exit_code, [&] { run_nmin(*o); }); });
  }
  {
    auto o = std::make_shared<HinfOpts>();
    CLI::App* s =
        analyze->add_subcommand("hinf", "cooperative H-infinity feasibility and steady state (eq. (23)-(32))");
    s->add_option("--agents", o->agents, "N agents evenly spaced on a circle");
    s->add_option("--radius", o->radius, "circle radius a");
    s->add_option("--q", o->q, "Q = q I (error weight, sigma_1^2)");
    s->add_option("--w", o->w, "W = w I (reading-noise weight, sigma_3^2)");
    s->add_option("--v", o->v, "V = v I (model-noise weight, sigma_2^2)");
    s->add_option("--gamma", o->gamma, "attenuation level gamma to check (default 2 x the sufficient bound)");
    s->add_flag("--json", o->json, "print one JSON object");
    s->callback([o, &exit_code] { guarded(exit_code, [&] { run_hinf(*o); }); });
  }
  {
    auto o = std::make_shared<KalmanOpts>();
    CLI::App* s = analyze->add_subcommand("kalman", "cooperative Kalman steady-state covariance (eq. (42)-(43))");
    s->add_option("--agents", o->agents, "N agents evenly spaced on a circle");
    s->add_option("--radius", o->radius, "circle radius a");
    s->add_option("--sigma-v", o->sigma_v, "model-noise standard deviation sigma_2 (V = sigma_2^2 I)");
    s->add_option("--sigma-w", o->sigma_w, "reading-noise standard deviation sigma_3 (W = sigma_3^2 I)");
    s->add_flag("--json", o->json, "print one JSON object");
    s->callback([o, &exit_code] { guarded(exit_code, [&] { run_kalman(*o); }); });
  }
}

}  // namespace swarm::analyze
