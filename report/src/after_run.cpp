#include <filesystem>
#include <fstream>

#include "swarm/check/check.hpp"
#include "swarm/recorder/integrity.hpp"
#include "swarm/recorder/run_database.hpp"
#include "swarm/report/report.hpp"

namespace swarm::report {

nlohmann::json after_run(const std::string& run_dir, const ReportOptions& opts) {
  namespace fs = std::filesystem;
  using json = nlohmann::json;
  json out = {{"recording",
               {{"database", nullptr},
                {"recorded_everything", nullptr},
                {"missing", json::array()},
                {"unverified", json::array()},
                {"integrity", nullptr}}},
              {"invariant_violations", nullptr},
              {"violations", json::array()},
              {"report_dir", nullptr},
              {"pictures", json::array()},
              {"errors", json::array()}};
  std::string db;
  try {
    db = recorder::resolve_run_db(run_dir);
    out["recording"]["database"] = db;
  } catch (const std::exception& e) {
    out["errors"].push_back(e.what());
    return out;
  }
  // What the database itself lacks (no end-of-run marker, damage, rows that do not parse).
  try {
    recorder::RunDatabase rdb(db, recorder::RunDatabase::Mode::ReadOnly);
    out["recording"]["integrity"] = recorder::to_json(recorder::inspect(rdb.handle()));
  } catch (const std::exception& e) {
    out["recording"]["integrity"] = {{"readable", false}, {"finished", false}, {"problems", {e.what()}}};
  }
  // The loss check: the recorder's own report, else what it left in the database.
  {
    std::ifstream f(fs::path(run_dir) / "recorder.report.json");
    const json rep = f ? json::parse(f, nullptr, false) : json();
    if (rep.is_object() && rep.contains("completeness")) {
      const auto& c = rep["completeness"];
      for (const char* k : {"recorded_everything", "missing", "unverified"})
        if (c.contains(k)) out["recording"][k] = c[k];
    } else {
      out["errors"].push_back("no recorder.report.json: the recorder did not finish; recording not checked");
    }
  }
  try {
    const auto v = check::check_run(db);
    out["invariant_violations"] = v.size();
    for (std::size_t i = 0; i < v.size() && i < 100; ++i) out["violations"].push_back(v[i].kind + ": " + v[i].message);
  } catch (const std::exception& e) {
    out["errors"].push_back(std::string("swarm check: ") + e.what());
  }
  try {
    const ReportResult r = make_report(db, "", opts);
    out["report_dir"] = r.out_dir;
    for (const char* mission : {"tracking", "surface"})
      if (r.summary.contains(mission)) out[mission] = r.summary[mission];
    for (const auto& f : r.files)
      if (fs::path(f).extension() == ".png") out["pictures"].push_back(f);
  } catch (const std::exception& e) {
    out["errors"].push_back(std::string("swarm report: ") + e.what());
  }
  return out;
}

}  // namespace swarm::report
