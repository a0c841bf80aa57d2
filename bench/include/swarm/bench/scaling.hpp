#pragma once
// `swarm bench --scaling`: the start-up of swarms of growing size, swarm beside raw Cyclone DDS,
// as a table (scaling.csv, the `scaling` object of --json) and a picture (scaling.png). The pure
// parts are here: the size lists of the command line, the table, the ETA; the runs are in
// bench/src/scaling.cpp.
#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace swarm::bench {

// One size of the curve: `agents` agents, `per_process` of them in each process (1: one process
// per agent; more: pack mode, `swarm run --agents-per-process`).
struct ScalingSize {
  int agents = 0;
  int per_process = 1;
  int processes() const { return (agents + per_process - 1) / per_process; }
  bool operator==(const ScalingSize& o) const { return agents == o.agents && per_process == o.per_process; }
};

// The most processes of one run with the shipped DDS config (`swarm run --agents`).
inline constexpr int kScalingMaxProcesses = 247;
// The pack size of a packed size given without one ("500" is "500x16").
inline constexpr int kScalingDefaultPerProcess = 16;

// The sizes of `--scaling-sizes` (packed false: process counts "8,16,32", each 2 to 247) or of
// `--scaling-packed` (packed true: agent counts with an optional pack size, "100,250x16,1000x40";
// 2 to 10000 agents, K from 2 to the agents, at most 247 processes). "none" is the empty list.
// Throws std::invalid_argument whose message names `flag` and the entry that is wrong.
std::vector<ScalingSize> parse_scaling_sizes(const std::string& flag, const std::string& text, bool packed);

// The default sizes: unpacked 8, 16, 32, 64, 128, 200 processes; packed 100, 250, 500, 1000
// agents at K = 16. quick: 4 and 8 processes, 32 agents packed.
std::vector<ScalingSize> default_scaling_sizes(bool quick, bool packed);

// The columns of scaling.csv, in order; every row of the `scaling` object has them as keys.
const std::vector<std::string>& scaling_columns();

// scaling.csv: a header of scaling_columns(), then one line per row ("" for a null).
std::string scaling_csv(const nlohmann::json& rows);

// The seconds a run of this size is expected to take (a guess, rough by design: start-up grows
// with the square of the participants), at most about timeout_s (raw) or twice it (swarm: a size
// not all present by then steps on without the missing agents). For the ETA of the
// progress lines, scaled by how the runs so far compared with their guesses.
double scaling_guess_s(const ScalingSize& s, bool raw, double timeout_s);
// The seconds left: the guesses of the runs left, times (seconds taken / guessed) of the runs
// done (1 before any is done).
double scaling_eta_s(double done_guess_s, double done_taken_s, double left_guess_s);

// The table a user reads (format_bench prints it under the others).
std::string format_scaling(const nlohmann::json& scaling);

}  // namespace swarm::bench
