// swarm reproduce: every thesis experiment as an in-process sweep and one real multi-process run,
// beside the thesis's figures (reproduce/, thesis/).
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <iostream>
#include <memory>

#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "swarm/reproduce/reproduce.hpp"
#include "swarm/runtime/process.hpp"
#include "swarm/runtime/signals.hpp"

namespace swarm::cli {
namespace {

struct ReproduceFlags {
  reproduce::Options options;
  std::vector<std::string> only;
  bool no_runs = false;
  bool json = false;
  bool quiet = false;
};

std::string experiments_list() {
  std::string s;
  std::string section;
  for (const auto& e : thesis::experiments()) {
    if (e.section != section) {
      section = e.section;
      s += "\n  " + section + ":";
    }
    s += " " + e.id;
  }
  return s;
}

}  // namespace

void add_reproduce(CLI::App& app, int& exit_code) {
  auto f = std::make_shared<ReproduceFlags>();
  CLI::App* cmd = app.add_subcommand(
      "reproduce",
      "Reproduce the thesis's results: for every thesis experiment (the shipped thesis-* scenarios) run\n"
      "an in-process sweep over seeds 1..N (as `swarm sweep`) and one real multi-process run of the\n"
      "scenario's own seed (as `swarm run`), put each figure the thesis reports beside swarm's median and\n"
      "spread with its tolerance, and draw the pictures that correspond to the thesis's figures. Writes\n"
      "OUT/REPORT.md, OUT/index.html (open it in a browser), OUT/reproduce.json, the pictures under\n"
      "OUT/figures and the runs' folders under OUT/runs.\n\n"
      "  swarm reproduce --out repro                      everything, " +
          std::to_string(reproduce::kDefaultSeeds) +
          " seeds (about 2 minutes on 2 cores)\n"
          "  swarm reproduce --only 6.3.2 --seeds 5 --out r   one section, quickly\n"
          "  swarm reproduce --only 6.3.1-r5 --only 7.4 --out r\n"
          "  swarm reproduce --no-runs --seeds 200 --out r    the table from sweeps only (no pictures)\n\n"
          "Experiments (--only takes a section, an experiment or a scenario name):" +
          experiments_list() +
          "\n\n"
          "The reference figures and tolerances are in thesis/src/reference.cpp (the tests use the same);\n"
          "docs/REPRODUCE.md explains each row. Exit code: 0 every experiment within its tolerance, 1 one or\n"
          "more outside it (or an episode failed to run), 2 bad flags, 130 interrupted.");
  cmd->add_option("--out", f->options.out_dir, "folder for REPORT.md, index.html, figures/ and runs/")->required();
  cmd->add_option("--seeds", f->options.seeds, "in-process episodes per experiment (seeds 1..N)")
      ->capture_default_str()
      ->check(whole_number(1, 100000));
  cmd->add_option("--only", f->only,
                  "a section (6.3.2), an experiment (6.3.1-r5) or a scenario; repeatable, or comma-separated")
      ->delimiter(',');
  cmd->add_option("--jobs", f->options.jobs, "threads for the in-process sweeps (0: one per core)")
      ->capture_default_str();
  cmd->add_flag("--no-runs", f->no_runs, "skip the multi-process runs (no pictures; the run's rows say \"not run\")");
  cmd->add_flag("--json", f->json, "print reproduce.json's object on stdout");
  cmd->add_flag("--quiet", f->quiet, "no progress bar");
  cmd->callback([f, &exit_code] {
    exit_code = guarded(
        [&] {
          f->options.only = f->only;
          f->options.runs = !f->no_runs;
          f->options.scenarios_dir = runtime::share_path("scenarios");
          try {
            (void)reproduce::select(f->only);
          } catch (const std::invalid_argument& e) {
            std::fprintf(stderr, "error: %s\n", e.what());
            if (f->json)
              std::cout
                  << nlohmann::json{{"error", {{"kind", "bad_input"}, {"message", e.what()}}}, {"exit_code", 2}}.dump(2)
                  << std::endl;
            return static_cast<int>(runtime::kExitUsage);
          }
          const bool tty = ::isatty(STDERR_FILENO);
          const bool show = !f->quiet;
          auto last = std::chrono::steady_clock::now() - std::chrono::seconds(10);
          int last_decile = -1;
          std::string last_what;
          std::size_t width = 0;
          const auto progress = [&](const reproduce::Progress& p) {
            if (!show) return;
            const auto now = std::chrono::steady_clock::now();
            const std::string line = reproduce::progress_line(p);
            if (tty) {  // one line, redrawn at most 5 times a second (and at every multi-process run)
              const bool run = p.what.rfind("run ", 0) == 0 && p.what != last_what;
              if (!run && now - last < std::chrono::milliseconds(200) && p.fraction < 1.0) return;
              last = now;
              last_what = p.what;
              std::fprintf(stderr, "\r%s%s", line.c_str(),
                           std::string(width > line.size() ? width - line.size() : 0, ' ').c_str());
              width = line.size();
            } else {  // a log: a line every tenth of the work and at every run
              const int decile = static_cast<int>(p.fraction * 10);
              const bool run = p.what.rfind("run ", 0) == 0 && p.what != last_what;
              if (decile == last_decile && !run) return;
              last_decile = decile;
              last_what = p.what;
              std::fprintf(stderr, "%s\n", line.c_str());
            }
            std::fflush(stderr);
          };
          const reproduce::Result r = reproduce::run(f->options, progress);
          if (show && tty) std::fputc('\n', stderr);
          if (r.interrupted) {
            std::fprintf(stderr, "interrupted: no report written\n");
            return static_cast<int>(runtime::kExitInterrupted);
          }
          if (f->json) {
            std::cout << reproduce::to_json(r).dump(2) << std::endl;
          } else {
            std::size_t passed = 0;
            for (const auto& e : r.experiments) passed += e.passed;
            std::printf("%zu of %zu thesis experiments within their tolerances (%llu seeds each, %.0f s)\n", passed,
                        r.experiments.size(), static_cast<unsigned long long>(r.seeds), r.elapsed_s);
            for (const auto& e : r.experiments) {
              std::printf("  %-16s %s", e.experiment->id.c_str(), e.passed ? "pass" : "FAIL");
              for (const auto& c : e.checks)
                if (!c.pass)
                  std::printf("  [%s: %s]", thesis::metric_name(c.check.metric).c_str(), c.check.thesis.c_str());
              for (const auto& x : e.errors) std::printf("  [%s]", x.c_str());
              std::printf("\n");
            }
            std::printf("report: %s/REPORT.md, %s/index.html\n", f->options.out_dir.c_str(),
                        f->options.out_dir.c_str());
          }
          return static_cast<int>(r.passed ? runtime::kExitOk : runtime::kExitFailure);
        },
        f->json);
  });
}

}  // namespace swarm::cli
