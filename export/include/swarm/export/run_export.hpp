#pragma once
// Exports of a recorded run (RUN_DIR/run.db) to standard formats: MCAP, for Foxglove, PlotJuggler
// and the MCAP tools, and CSV, one file per topic, for pandas and spreadsheets. Both read the run
// database only (no DDS); what they write is described in docs/RECORDING.md, "Export".
#include <nlohmann/json.hpp>

#include <cstddef>
#include <cstdint>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace swarm::exporter {

// An export that could not be written (the output path, the stream); a run that cannot be read
// throws recorder::DatabaseError instead.
class ExportError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class Format { Mcap, Csv };
// "mcap" / "csv"; throws ExportError on anything else.
Format parse_format(const std::string& name);
const char* to_string(Format f);

struct ExportOptions {
  std::string out;                   // file (MCAP) or folder (CSV); "" = the default below
  std::string library = "swarm";     // MCAP Header's library
  std::size_t chunk_size = 1 << 20;  // MCAP chunk size in bytes (uncompressed)
};

// What one MCAP channel or one CSV file holds.
struct ExportedStream {
  std::string name;         // MCAP: the channel's topic (/swarm/agent_0/pose); CSV: the file name (pose.csv)
  std::string table;        // the run database's table
  std::string topic;        // the DDS topic (swarm/pose), "" for a table that is not a topic's
  std::uint64_t count = 0;  // messages or rows
};

struct ExportResult {
  Format format = Format::Mcap;
  std::string path;            // the MCAP file, or the CSV folder
  std::uint64_t bytes = 0;     // size written (all files for CSV)
  std::uint64_t messages = 0;  // messages (MCAP) or data rows of the topics' files (CSV)
  std::uint64_t chunks = 0;    // MCAP only
  std::vector<ExportedStream> streams;
  std::vector<std::string> files;  // every file written
  nlohmann::json to_json() const;
};

// RUN is a run folder or its run.db. MCAP default out: RUN_DIR/run.mcap; CSV default out:
// RUN_DIR/csv/. An existing MCAP file is replaced (written to PATH.tmp and renamed, so a failed
// export leaves no partial file); CSV files in the folder are replaced.
ExportResult export_mcap(const std::string& run, const ExportOptions& opts = {});
ExportResult export_csv(const std::string& run, const ExportOptions& opts = {});
ExportResult export_run(const std::string& run, Format format, const ExportOptions& opts = {});

}  // namespace swarm::exporter
