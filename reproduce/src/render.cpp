// REPORT.md, index.html and the JSON object of a reproduce result.
#include <cmath>
#include <cstdio>
#include <sstream>

#include "swarm/reproduce/reproduce.hpp"

namespace swarm::reproduce {
namespace {

std::string num(double v) {
  if (std::isnan(v)) return "-";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char b[32];
  const double a = std::abs(v);
  if (a != 0 && a < 0.01)
    std::snprintf(b, sizeof b, "%.2g", v);
  else if (a < 10)
    std::snprintf(b, sizeof b, "%.2f", v);
  else if (a < 100)
    std::snprintf(b, sizeof b, "%.1f", v);
  else
    std::snprintf(b, sizeof b, "%.0f", v);
  std::string s = b;
  if (s.find('.') != std::string::npos && s.find('e') == std::string::npos) {  // 4.10 -> 4.1, 3.00 -> 3
    while (s.back() == '0') s.pop_back();
    if (s.back() == '.') s.pop_back();
  }
  return s;
}

std::string percent(double f) { return std::isnan(f) ? "-" : num(100.0 * f) + "%"; }

bool ran_run_check(const CheckResult& c, const ExperimentResult& e) {
  return c.check.source != thesis::Source::Run || e.ran;
}

// "median 82 (p10-p90 80-97, 41 of 50 runs)", "49/50 (98%)", "3 (the multi-process run)"
std::string value_text(const CheckResult& c, const ExperimentResult& e) {
  const Measured& m = c.measured;
  if (!ran_run_check(c, e)) return "not run (--no-runs)";
  if (c.check.source == thesis::Source::Run)
    return std::isnan(m.value) ? "- (the run gave none)" : num(m.value) + " (the multi-process run)";
  if (thesis::is_rate(c.check.metric)) {
    const auto k = static_cast<long>(std::lround(m.value * static_cast<double>(m.of)));
    return std::to_string(k) + "/" + std::to_string(m.of) + " (" + percent(m.value) + ")";
  }
  if (m.n == 0) return "- (no run gave one)";
  const bool fraction = c.check.metric == thesis::Metric::WithinTwentyDeg;
  const auto f = [&](double v) { return fraction ? percent(v) : num(v); };
  std::string s = f(m.value);
  if (m.n > 1) s += " (p10-p90 " + f(m.p10) + "-" + f(m.p90) + ")";
  if (m.n != m.of) s += ", " + std::to_string(m.n) + " of " + std::to_string(m.of) + " runs";
  return s;
}

std::string tolerance_text(const thesis::Check& c) {
  if (c.informational) return "reported, not held";
  const bool fraction = thesis::is_rate(c.metric) || c.metric == thesis::Metric::WithinTwentyDeg;
  const auto f = [&](double v) { return fraction ? percent(v) : num(v); };
  if (c.lo == c.hi) return "= " + f(c.lo);
  if (std::isinf(c.hi) || (fraction && c.hi >= 1.0)) return ">= " + f(c.lo);
  if (std::isinf(c.lo) || c.lo <= 0.0) return "<= " + f(c.hi);
  return f(c.lo) + " to " + f(c.hi);
}

std::string verdict(const CheckResult& c, const ExperimentResult& e) {
  if (c.check.informational || !ran_run_check(c, e)) return "-";
  return c.pass ? "pass" : "FAIL";
}

std::string html_escape(const std::string& s) {
  std::string o;
  for (const char c : s) {
    switch (c) {
      case '&': o += "&amp;"; break;
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '"': o += "&quot;"; break;
      default: o += c;
    }
  }
  return o;
}

std::string md_cell(std::string s) {
  std::string o;
  for (const char c : s) o += c == '|' ? std::string("\\|") : std::string(1, c);
  return o;
}

std::string minutes(double s) {
  char b[32];
  std::snprintf(b, sizeof b, "%d min %02d s", static_cast<int>(s) / 60, static_cast<int>(s) % 60);
  return b;
}

std::string headline(const Result& r) {
  std::size_t passed = 0;
  for (const auto& e : r.experiments) passed += e.passed;
  std::ostringstream o;
  o << passed << " of " << r.experiments.size() << " experiments within their tolerances; " << r.seeds
    << " in-process seeds each (" << r.jobs << " threads) and one multi-process run; " << minutes(r.elapsed_s)
    << " (sweeps " << minutes(r.sweeps_s) << ", runs " << minutes(r.runs_s) << ")";
  return o.str();
}

}  // namespace

nlohmann::json to_json(const Result& r) {
  nlohmann::json ex = nlohmann::json::array();
  for (const auto& e : r.experiments) {
    nlohmann::json checks = nlohmann::json::array();
    for (const auto& c : e.checks) {
      const auto v = [](double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr); };
      checks.push_back({{"metric", thesis::metric_name(c.check.metric)},
                        {"source", c.check.source == thesis::Source::Run ? "run" : "sweep"},
                        {"thesis", c.check.thesis},
                        {"value", v(c.measured.value)},
                        {"p10", v(c.measured.p10)},
                        {"p90", v(c.measured.p90)},
                        {"n", c.measured.n},
                        {"of", c.measured.of},
                        {"lo", v(c.check.lo)},
                        {"hi", v(c.check.hi)},
                        {"tolerance", tolerance_text(c.check)},
                        {"informational", c.check.informational},
                        {"note", c.check.note},
                        {"pass", c.pass}});
    }
    nlohmann::json figs = nlohmann::json::array();
    for (const auto& f : e.figures)
      figs.push_back({{"thesis", f.figure.thesis},
                      {"picture", f.figure.picture},
                      {"caption", f.figure.caption},
                      {"file", f.file.empty() ? nlohmann::json(nullptr) : nlohmann::json(f.file)}});
    ex.push_back({{"id", e.experiment->id},
                  {"section", e.experiment->section},
                  {"scenario", e.experiment->scenario},
                  {"title", e.experiment->title},
                  {"episodes", e.episodes},
                  {"failed", e.failed},
                  {"errors", e.errors},
                  {"sweep_cpu_s", e.sweep_s},
                  {"run", e.ran ? nlohmann::json{{"seed", e.run_seed},
                                                 {"dir", e.run_dir},
                                                 {"error", e.run_error},
                                                 {"outcome", e.run_outcome},
                                                 {"wall_s", e.run_s}}
                                : nlohmann::json(nullptr)},
                  {"checks", checks},
                  {"figures", figs},
                  {"passed", e.passed}});
  }
  return {{"seeds", r.seeds},   {"jobs", r.jobs},     {"elapsed_s", r.elapsed_s},     {"sweeps_s", r.sweeps_s},
          {"runs_s", r.runs_s}, {"passed", r.passed}, {"interrupted", r.interrupted}, {"experiments", ex},
          {"files", r.files}};
}

std::string markdown(const Result& r) {
  std::ostringstream o;
  o << "# The thesis's results, reproduced by swarm\n\n"
    << headline(r) << ".\n\n"
    << "Each row is one figure the thesis reports for one of its runs, beside swarm's: the median over the in-process "
       "episodes of seeds 1-"
    << r.seeds
    << " (the agents' own logic and the group protocol on the in-memory bus) with the "
       "10th-90th percentile spread, or, where the row says so, the one real multi-process run (one process per agent "
       "over Cyclone DDS) of the scenario's own seed. The thesis reports one trial per experiment. `swarm reproduce` made "
       "this file; `swarm sweep SCENARIO --seeds N` and `swarm run SCENARIO` give each row again.\n\n"
    << "| experiment | scenario | thesis | swarm measures | swarm | tolerance | verdict | erratum / variant |\n"
    << "|---|---|---|---|---|---|---|---|\n";
  for (const auto& e : r.experiments)
    for (const auto& c : e.checks)
      o << "| " << e.experiment->id << " | `" << e.experiment->scenario << "` | " << md_cell(c.check.thesis) << " | "
        << md_cell(thesis::metric_name(c.check.metric)) << " | " << md_cell(value_text(c, e)) << " | "
        << md_cell(tolerance_text(c.check)) << " | " << verdict(c, e) << " | " << md_cell(c.check.note) << " |\n";
  bool any_error = false;
  for (const auto& e : r.experiments) any_error = any_error || !e.errors.empty();
  if (any_error) {
    o << "\n## Episodes that did not run\n\n";
    for (const auto& e : r.experiments)
      for (const auto& x : e.errors) o << "- " << e.experiment->id << ": " << x << "\n";
  }
  o << "\n## Figures\n\nFrom each experiment's multi-process run (its folder under `runs/`), drawn by the report library "
       "(`swarm report`); each caption says what the thesis's figure shows.\n";
  for (const auto& e : r.experiments) {
    o << "\n### " << e.experiment->id << ": " << e.experiment->title << "\n\n";
    if (e.ran)
      o << "The multi-process run (seed " << e.run_seed << ", `" << e.run_dir
        << "`): " << (e.run_outcome.empty() ? "did not run" : e.run_outcome) << ".\n\n";
    for (const auto& f : e.figures) {
      if (f.file.empty()) {
        o << "- " << f.figure.thesis << ": " << f.figure.caption << " (no `" << f.figure.picture
          << ".png`: " << (e.ran ? "the run drew none" : "no multi-process run") << ")\n";
        continue;
      }
      o << "![" << f.figure.thesis << ": " << f.figure.picture << "](" << f.file << ")\n\n*" << f.figure.thesis
        << " (thesis): " << f.figure.caption << "*\n\n";
    }
  }
  return o.str();
}

std::string html(const Result& r) {
  std::ostringstream o;
  o << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>swarm reproduce: the thesis's results</title>\n"
       "<style>body{font-family:sans-serif;max-width:1200px;margin:2em auto;padding:0 1em;color:#222}"
       "table{border-collapse:collapse;font-size:14px}td,th{border:1px solid #ccc;padding:4px 8px;text-align:left;vertical-align:top}"
       "th{background:#f3f3f3}.pass{color:#176f2c;font-weight:bold}.fail{color:#b00020;font-weight:bold}"
       "figure{display:inline-block;width:560px;margin:0 1em 1.5em 0;vertical-align:top}figure img{width:100%;border:1px solid #ddd}"
       "figcaption{font-size:13px}.note{color:#555;font-size:12px}</style></head><body>\n"
    << "<h1>The thesis's results, reproduced by swarm</h1>\n<p id=\"headline\">" << html_escape(headline(r))
    << ".</p>\n"
    << "<p>Each row is one figure the thesis reports, beside swarm's: the median over the in-process episodes of seeds 1-"
    << r.seeds
    << " with the 10th-90th percentile spread, or the one real multi-process run of the scenario's own seed where "
       "the row says so. The thesis reports one trial per experiment. Also as <a href=\"REPORT.md\">REPORT.md</a> and "
       "<a href=\"reproduce.json\">reproduce.json</a>.</p>\n"
    << "<table id=\"results\"><tr><th>experiment</th><th>scenario</th><th>thesis</th><th>swarm measures</th><th>swarm</th>"
       "<th>tolerance</th><th>verdict</th><th>erratum / variant</th></tr>\n";
  for (const auto& e : r.experiments)
    for (const auto& c : e.checks) {
      const std::string v = verdict(c, e);
      o << "<tr><td><a href=\"#" << e.experiment->id << "\">" << e.experiment->id << "</a></td><td>"
        << e.experiment->scenario << "</td><td>" << html_escape(c.check.thesis) << "</td><td>"
        << html_escape(thesis::metric_name(c.check.metric)) << "</td><td>" << html_escape(value_text(c, e))
        << "</td><td>" << html_escape(tolerance_text(c.check)) << "</td><td class=\""
        << (v == "pass"   ? "pass"
            : v == "FAIL" ? "fail"
                          : "")
        << "\">" << v << "</td><td class=\"note\">" << html_escape(c.check.note) << "</td></tr>\n";
    }
  o << "</table>\n";
  for (const auto& e : r.experiments) {
    o << "<h2 id=\"" << e.experiment->id << "\">" << e.experiment->id << ": " << html_escape(e.experiment->title)
      << "</h2>\n";
    if (e.ran)
      o << "<p>The multi-process run (seed " << e.run_seed << ", <a href=\"" << e.run_dir << "\">" << e.run_dir
        << "</a>): " << html_escape(e.run_outcome.empty() ? "did not run" : e.run_outcome) << ".</p>\n";
    for (const auto& x : e.errors) o << "<p class=\"fail\">" << html_escape(x) << "</p>\n";
    for (const auto& f : e.figures) {
      if (f.file.empty()) {
        o << "<p class=\"note\">" << html_escape(f.figure.thesis) << ": no " << f.figure.picture << ".png ("
          << (e.ran ? "the run drew none" : "no multi-process run") << ")</p>\n";
        continue;
      }
      o << "<figure><img src=\"" << f.file << "\" alt=\"" << html_escape(f.figure.thesis + ": " + f.figure.picture)
        << "\"><figcaption><b>" << html_escape(f.figure.thesis) << "</b> (thesis): " << html_escape(f.figure.caption)
        << "</figcaption></figure>\n";
    }
  }
  o << "</body></html>\n";
  return o.str();
}

}  // namespace swarm::reproduce
