// Writes the scenario fuzzer's seeds into DIR: every file of the bad-file table
// (tests/scenario/bad_files.hpp) and a few `--set` forms of a good file. The shipped scenarios
// (scenarios/*.yaml) are the other seed folder. Usage: write_scenario_seeds DIR
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "bad_files.hpp"

namespace {

bool write(const std::filesystem::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << text;
  return static_cast<bool>(out);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s DIR\n", argv[0]);
    return 2;
  }
  const std::filesystem::path dir = argv[1];
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  int written = 0;
  for (const auto& bad : swarm::scenario::testdata::kBadFiles)
    if (write(dir / (std::string("bad-") + bad.name + ".yaml"), bad.yaml)) ++written;
  const std::string good = "field: {kind: bowl}\nagents: {count: 4, region: {min: [0, 0], max: [2, 2]}}\n";
  const char* sets[] = {"stop.max_steps=50",       "faults[0].step=20", "agents.region.min=[0, 0]",
                        "strategy.type=switching", "clock.dt=0.5",      "noise={kind: gaussian, sigma: 1}"};
  for (const char* set : sets)
    if (write(dir / (std::string("set-") + std::to_string(written) + ".yaml"),
              std::string("#--set ") + set + "\n" + good))
      ++written;
  if (written == 0) {
    std::fprintf(stderr, "write_scenario_seeds: cannot write into %s\n", dir.c_str());
    return 1;
  }
  return 0;
}
