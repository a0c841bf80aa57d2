#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "swarm/runtime/process.hpp"

namespace swarm::cli {
namespace {
namespace fs = std::filesystem;
using nlohmann::json;

// One run folder as `swarm runs` sees it.
struct RunFolder {
  fs::path path;
  std::string scenario, verdict;
  std::optional<std::uint64_t> seed;
  std::uintmax_t bytes = 0;
  fs::file_time_type changed;  // the newest of the folder and its top-level entries
  bool finished = false;       // has summary.json
};

bool looks_like_run(const fs::path& d) {
  return fs::exists(d / "summary.json") || fs::exists(d / "run.db") ||
         (fs::exists(d / "scenario.yaml") && fs::exists(d / "launcher.log"));
}

std::string verdict_of(const json& s) {
  const std::string reason = s.value("reason", std::string("unknown"));
  if (s.value("converged", false)) return "converged";
  if (s.contains("tracking") || s.contains("surface")) return reason == "max_steps" ? "completed (max_steps)" : reason;
  if (reason == "interrupted") return "interrupted";
  return "not converged (" + reason + ")";
}

RunFolder read_run(const fs::path& d) {
  RunFolder r;
  r.path = d;
  std::error_code ec;
  r.changed = fs::last_write_time(d, ec);
  for (const auto& e : fs::recursive_directory_iterator(d, fs::directory_options::skip_permission_denied, ec)) {
    if (e.is_regular_file(ec)) r.bytes += e.file_size(ec);
    if (e.path().parent_path() == d) r.changed = std::max(r.changed, e.last_write_time(ec));
  }
  std::ifstream f(d / "summary.json");
  const json s = f ? json::parse(f, nullptr, false) : json();
  if (s.is_object()) {
    r.finished = true;
    r.scenario = s.value("scenario", std::string("?"));
    if (s.contains("seed") && s["seed"].is_number_unsigned()) r.seed = s["seed"].get<std::uint64_t>();
    r.verdict = verdict_of(s);
  } else {
    r.scenario = "?";
    r.verdict = "unfinished (no summary.json)";
  }
  return r;
}

std::string human_size(std::uintmax_t b) {
  char buf[32];
  if (b < 1024)
    std::snprintf(buf, sizeof buf, "%ju B", b);
  else if (b < 1024 * 1024)
    std::snprintf(buf, sizeof buf, "%.1f KB", static_cast<double>(b) / 1024.0);
  else if (b < 1024ull * 1024 * 1024)
    std::snprintf(buf, sizeof buf, "%.1f MB", static_cast<double>(b) / (1024.0 * 1024.0));
  else
    std::snprintf(buf, sizeof buf, "%.2f GB", static_cast<double>(b) / (1024.0 * 1024.0 * 1024.0));
  return buf;
}

double age_days(const fs::file_time_type& t) {
  return std::chrono::duration<double>(fs::file_time_type::clock::now() - t).count() / 86400.0;
}

}  // namespace

// `swarm runs`: the run folders under DIR with what each summary.json says, and pruning of old ones.
void add_runs(CLI::App& app, int& exit_code) {
  struct Opts {
    std::string dir = "runs";
    bool json = false, prune = false, dry_run = false;
    std::optional<std::uint64_t> keep;
    std::optional<double> older_than;
  };
  auto o = std::make_shared<Opts>();
  CLI::App* cmd = app.add_subcommand(
      "runs",
      "List the run folders in DIR (default runs/), oldest first: scenario, seed, verdict (from each folder's\n"
      "summary.json), size and age. --prune removes old ones: those beyond the newest --keep N, or older than\n"
      "--older-than DAYS (both: only runs that are both). A folder without summary.json that changed in\n"
      "the last hour may be a live run and is never removed. Nothing is asked.\n"
      "Exit code: 0 done, 1 something could not be removed, 2 bad flags or no such folder.");
  cmd->add_option("dir", o->dir, "the folder holding run folders")->capture_default_str();
  cmd->add_flag("--json", o->json,
                "print one JSON object: runs [{path, scenario, seed, verdict, bytes, age_days}], removed");
  cmd->add_flag("--prune", o->prune, "remove old run folders (needs --keep or --older-than)");
  cmd->add_option("--keep", o->keep, "with --prune: keep the N newest runs")->check(whole_number(0, 1000000));
  cmd->add_option("--older-than", o->older_than, "with --prune: remove runs older than DAYS (a number, e.g. 0.5)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_flag("--dry-run", o->dry_run, "with --prune: list what would be removed, remove nothing");
  cmd->callback([o, &exit_code] {
    exit_code = guarded([&] {
      if (o->prune && !o->keep && !o->older_than) {
        std::fprintf(stderr, "error: swarm runs --prune needs --keep N or --older-than DAYS (or both)\n");
        return static_cast<int>(runtime::kExitUsage);
      }
      if (!o->prune && (o->keep || o->older_than || o->dry_run)) {
        std::fprintf(stderr, "error: --keep, --older-than and --dry-run go with --prune\n");
        return static_cast<int>(runtime::kExitUsage);
      }
      std::error_code ec;
      if (!fs::is_directory(o->dir, ec)) {
        std::fprintf(stderr, "error: no such folder: %s (runs are written to runs/ of the folder swarm run ran in)\n",
                     o->dir.c_str());
        return static_cast<int>(runtime::kExitUsage);
      }
      std::vector<RunFolder> runs;
      for (const auto& e : fs::directory_iterator(o->dir, ec))
        if (e.is_directory(ec) && looks_like_run(e.path())) runs.push_back(read_run(e.path()));
      std::sort(runs.begin(), runs.end(), [](const RunFolder& a, const RunFolder& b) {
        return a.changed != b.changed ? a.changed < b.changed : a.path < b.path;
      });
      std::vector<std::string> removed, errors;
      if (o->prune) {
        const std::size_t n = runs.size();
        std::vector<RunFolder> kept;
        for (std::size_t i = 0; i < n; ++i) {
          const RunFolder& r = runs[i];
          const bool beyond_keep = !o->keep || n - i > *o->keep;  // runs are oldest first
          const bool old = !o->older_than || age_days(r.changed) > *o->older_than;
          const bool maybe_live = !r.finished && age_days(r.changed) < 1.0 / 24.0;
          if (!(beyond_keep && old) || maybe_live) {
            kept.push_back(r);
            continue;
          }
          if (!o->dry_run) fs::remove_all(r.path, ec);
          if (ec)
            errors.push_back("cannot remove " + r.path.string() + ": " + ec.message());
          else
            removed.push_back(r.path.string());
          ec.clear();
        }
        runs = kept;
      }
      if (o->json) {
        json list = json::array();
        for (const auto& r : runs)
          list.push_back({{"path", r.path.string()},
                          {"scenario", r.scenario},
                          {"seed", r.seed ? json(*r.seed) : json(nullptr)},
                          {"verdict", r.verdict},
                          {"bytes", r.bytes},
                          {"age_days", age_days(r.changed)}});
        json j = {{"runs", list}};
        if (o->prune) j.update({{"removed", removed}, {"dry_run", o->dry_run}, {"errors", errors}});
        std::cout << j.dump(2) << std::endl;
      } else {
        for (const auto& r : removed) std::printf("%s %s\n", o->dry_run ? "would remove" : "removed", r.c_str());
        if (runs.empty()) std::printf("no runs in %s\n", o->dir.c_str());
        std::size_t w = 0;
        for (const auto& r : runs) w = std::max(w, r.path.filename().string().size());
        for (const auto& r : runs) {
          const double d = age_days(r.changed);
          char age[32];
          if (d < 1.0 / 24.0)
            std::snprintf(age, sizeof age, "%.0f min", d * 1440.0);
          else if (d < 2.0)
            std::snprintf(age, sizeof age, "%.1f h", d * 24.0);
          else
            std::snprintf(age, sizeof age, "%.0f days", d);
          std::printf("%-*s  %-24s seed %-6s %-30s %9s  %s ago\n", static_cast<int>(w),
                      r.path.filename().string().c_str(), r.scenario.c_str(),
                      r.seed ? std::to_string(*r.seed).c_str() : "?", r.verdict.c_str(), human_size(r.bytes).c_str(),
                      age);
        }
        for (const auto& e : errors) std::fprintf(stderr, "error: %s\n", e.c_str());
      }
      return static_cast<int>(errors.empty() ? runtime::kExitOk : runtime::kExitFailure);
    });
  });
}

}  // namespace swarm::cli
