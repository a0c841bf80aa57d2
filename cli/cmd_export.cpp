#include <cstdio>
#include <iostream>
#include <memory>

#include "commands.hpp"
#include "swarm/export/run_export.hpp"
#include "swarm/runtime/process.hpp"

namespace swarm::cli {

std::string export_line(const exporter::ExportResult& r) {
  char size[32];
  std::snprintf(size, sizeof size, "%.1f MB", static_cast<double>(r.bytes) / 1e6);
  std::string s = std::string(exporter::to_string(r.format)) + ": " + r.path + " (" + size + ", " +
                  std::to_string(r.messages) + (r.format == exporter::Format::Mcap ? " messages on " : " rows in ") +
                  std::to_string(r.streams.size()) + (r.format == exporter::Format::Mcap ? " channels)" : " files)");
  return s;
}

void add_export(CLI::App& app, int& exit_code) {
  struct Opts {
    std::string run, format = "mcap", out;
    std::size_t chunk_size = 1 << 20;
    bool json = false;
  };
  auto o = std::make_shared<Opts>();
  CLI::App* cmd = app.add_subcommand(
      "export",
      "Export a recorded run (its run.db) to a standard format.\n"
      "  mcap: one file for Foxglove, PlotJuggler and the MCAP tools: one JSON-schema channel per topic\n"
      "        (per agent for poses, readings and measurements: /swarm/agent_<id>/pose), log time = when\n"
      "        the recorder took the sample, publish time = the world clock's time at its step; chunked,\n"
      "        indexed, with a summary (default RUN/run.mcap).\n"
      "  csv:  one file per topic with a header row, for pandas (pose.csv, reading.csv, ..., event.csv),\n"
      "        plus run.csv, agent.csv, fault.csv, publisher_report.csv, completeness.csv (default RUN/csv/).\n"
      "Exit code: 0 written, 1 failure (e.g. the output cannot be written), 2 no such run or a bad flag.");
  cmd->add_option("run", o->run, "a run folder (runs/...) or its run.db")->required();
  cmd->add_option("--format", o->format, "mcap or csv")->capture_default_str()->check(CLI::IsMember({"mcap", "csv"}));
  cmd->add_option("--out", o->out, "the MCAP file, or the CSV folder (default: in the run folder)");
  cmd->add_option("--chunk-size", o->chunk_size, "MCAP: bytes of messages per chunk")
      ->capture_default_str()
      ->check(CLI::Range(std::size_t{1024}, std::size_t{1} << 30));
  cmd->add_flag("--json", o->json, "print {format, path, bytes, messages, files, streams} as one JSON object");
  cmd->callback([o, &exit_code] {
    exit_code = guarded([&] {
      exporter::ExportOptions eo;
      eo.out = o->out;
      eo.chunk_size = o->chunk_size;
      eo.library = std::string("swarm ") + SWARM_VERSION;
      const auto r = exporter::export_run(o->run, exporter::parse_format(o->format), eo);
      if (o->json)
        std::cout << r.to_json().dump(2) << std::endl;
      else
        std::cout << export_line(r) << std::endl;
      return runtime::kExitOk;
    });
  });
}

}  // namespace swarm::cli
