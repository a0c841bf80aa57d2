// swarm-recorder-bench: how many rows per second RunDatabase sustains when fed a swarm's poses,
// readings and measurements (default 128 agents at 50 Hz for 20 simulated seconds), as fast as
// it can, in the recorder's batching (10000 rows or 100 ms; --paced: at the real rate). Prints one JSON object.
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <thread>

#include <sys/resource.h>

#include "swarm/recorder/run_database.hpp"

int main(int argc, char** argv) {
  CLI::App app{"swarm-recorder-bench: sustained rows/s of the run database for a simulated swarm",
               "swarm-recorder-bench"};
  int agents = 128;
  double hz = 50.0, seconds = 20.0;
  std::string path = (std::filesystem::temp_directory_path() / "swarm-recorder-bench.db").string();
  std::size_t batch_rows = 10000;
  int batch_ms = 100;
  bool paced = false;
  app.add_option("--agents", agents)->capture_default_str();
  app.add_option("--hz", hz, "steps per second of every agent")->capture_default_str();
  app.add_option("--seconds", seconds, "simulated seconds")->capture_default_str();
  app.add_option("--db", path, "database file (replaced)")->capture_default_str();
  app.add_option("--batch-rows", batch_rows)->capture_default_str();
  app.add_option("--batch-ms", batch_ms)->capture_default_str();
  app.add_flag("--paced", paced, "feed at the real rate (one step every 1/hz s) and report the CPU share used");
  CLI11_PARSE(app, argc, argv);
  for (const char* suffix : {"", "-wal", "-shm"}) std::filesystem::remove(path + suffix);
  using namespace swarm;
  const auto steps = static_cast<std::uint64_t>(std::llround(hz * seconds));
  const auto t0 = std::chrono::steady_clock::now();
  std::uint64_t rows = 0, commits = 0;
  {
    recorder::RunDatabase db(path, recorder::RunDatabase::Mode::Create,
                             {batch_rows, std::chrono::milliseconds(batch_ms)});
    db.begin_run({"bench", "name: bench\n", 1, "swarm-recorder-bench", "", "", 0.0});
    msg::Pose p;
    msg::Reading r;
    msg::Measurement m;
    for (std::uint64_t k = 0; k < steps; ++k) {
      const double t = static_cast<double>(k) / hz;
      if (paced) {
        std::this_thread::sleep_until(
            t0 + std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(t)));
        db.tick();
      }
      for (int a = 0; a < agents; ++a) {
        const Vec3 pos(std::cos(t + a), std::sin(t + a), 0.0);
        p.agent_id = r.agent_id = m.agent_id = static_cast<msg::AgentId>(a);
        p.step = r.step = m.step = k;
        p.time_s = t;
        p.position = r.position = m.position = pos;
        p.mode = msg::Mode::Individual;
        db.add(p, t);
        r.deliver_step = k + 1;
        r.value = pos.squaredNorm();
        r.taken_time_s = t;
        r.delivered_time_s = t + 0.002;
        db.add(r, t);
        m.value = r.value;
        m.noise_variance = 0.01;
        db.add(m, t);
      }
    }
    db.flush();
    rows = db.rows();
    commits = db.commits();
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  const double cpu = static_cast<double>(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) +
                     1e-6 * static_cast<double>(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec);
  const double needed = 3.0 * agents * hz;
  const nlohmann::json out = {{"agents", agents},
                              {"hz", hz},
                              {"simulated_s", seconds},
                              {"rows", rows},
                              {"commits", commits},
                              {"paced", paced},
                              {"wall_s", wall},
                              {"cpu_s", cpu},
                              {"cpu_share", cpu / wall},
                              {"cpu_us_per_row", 1e6 * cpu / static_cast<double>(rows)},
                              {"rows_per_s", static_cast<double>(rows) / wall},
                              {"needed_rows_per_s", needed},
                              {"headroom", static_cast<double>(rows) / wall / needed},
                              {"db_mb", static_cast<double>(std::filesystem::file_size(path)) / 1e6}};
  std::cout << out.dump(2) << std::endl;
  for (const char* suffix : {"", "-wal", "-shm"}) std::filesystem::remove(path + suffix);
  return 0;
}
