#include <cstdio>
#include <iostream>
#include <memory>

#include "commands.hpp"
#include "swarm/recorder/run_database.hpp"
#include "swarm/report/report.hpp"
#include "swarm/runtime/process.hpp"

namespace swarm::cli {

void add_report(CLI::App& app, int& exit_code) {
  struct Opts {
    std::string run, out;
    bool json = false, no_svg = false;
    int width = 1000, height = 750;
  };
  auto o = std::make_shared<Opts>();
  CLI::App* cmd = app.add_subcommand(
      "report",
      "Draw the pictures of a recorded run and summarise it: trajectories over the field's contour map\n"
      "(sources, switch points, formations), readings and the groups' filtered values over steps, the\n"
      "trace of the group filter's covariance and the average SNR (when groups estimated). PNG and SVG.\n"
      "Exit code: 0 written, 1 failure or an incomplete run (drawn as far as it was recorded), 2 no such\n"
      "run or one that cannot be read (damaged, truncated, a newer schema, rows that do not parse).");
  cmd->add_option("run", o->run, "a run folder (runs/...) or its run.db")->required();
  cmd->add_option("--out", o->out, "where to write (default: RUN/report)");
  cmd->add_option("--width", o->width, "picture width in pixels")->capture_default_str()->check(CLI::Range(200, 8000));
  cmd->add_option("--height", o->height, "picture height in pixels")
      ->capture_default_str()
      ->check(CLI::Range(150, 8000));
  cmd->add_flag("--no-svg", o->no_svg, "PNG only");
  cmd->add_flag("--json", o->json, "print the summary as one JSON object");
  cmd->callback([o, &exit_code] {
    exit_code = guarded(
        [&] {
          const report::ReportResult r = report::make_report(o->run, o->out, {o->width, o->height, !o->no_svg});
          if (o->json) {
            nlohmann::json j = r.summary;
            j["out_dir"] = r.out_dir;
            j["files"] = r.files;
            std::cout << j.dump(2) << std::endl;
          } else {
            std::cout << r.text << "  report folder: " << r.out_dir << std::endl;
          }
          return r.summary["database"].value("finished", true) ? runtime::kExitOk : runtime::kExitFailure;
        },
        o->json);
  });
}

}  // namespace swarm::cli
