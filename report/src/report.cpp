// make_report: the pictures of a recorded run (the thesis's Fig. 12-27 kinds) and its summary.
#include "swarm/report/report.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <utility>

#include "run_data.hpp"
#include "run_figures.hpp"
#include "surface_run.hpp"
#include "swarm/field/field.hpp"
#include "swarm/recorder/integrity.hpp"
#include "swarm/recorder/run_database.hpp"
#include "swarm/report/mission.hpp"
#include "swarm/scenario/scenario.hpp"
#include "tracking_run.hpp"

namespace swarm::report {
namespace fs = std::filesystem;

namespace {

std::unique_ptr<field::Field> field_of(const RunData& r, std::string& why) {
  if (r.scenario_text.empty()) {
    why = "no scenario text in the database";
    return nullptr;
  }
  try {
    return field::make_field(scenario::parse_scenario(r.scenario_text, r.scenario_name + ".yaml").world.field);
  } catch (const std::exception& e) {
    why = e.what();
    return nullptr;
  }
}

}  // namespace

ReportResult make_report(const std::string& run_db_or_dir, const std::string& out_dir, const ReportOptions& opts) {
  const std::string db_path = recorder::resolve_run_db(run_db_or_dir);
  RunData r;
  std::optional<tracking::TrackEpisode> track;
  std::optional<surface::SurfaceEpisode> surf;
  std::optional<scenario::Scenario> surf_scenario;
  std::optional<scenario::SwitchingParams> switching;  // a switching run's back-switch (the SNR threshold)
  std::optional<double> school_spacing;                // a fish school's spacing a (Fig. 10)
  std::string why;
  std::unique_ptr<field::Field> f;
  recorder::Integrity integrity;
  {
    recorder::RunDatabase db(db_path, recorder::RunDatabase::Mode::ReadOnly);
    integrity = recorder::inspect(db.handle());
    if (!integrity.readable) {
      std::string why;
      for (const auto& p : integrity.problems) why += (why.empty() ? "" : "; ") + p;
      throw recorder::DatabaseError(db_path + ": cannot be reported: " + why);
    }
    r = load_run(db.handle());
    f = field_of(r, why);
    // The run's scenario, when it still parses (it says which target a tracking group tracks,
    // and a level-surface run's level).
    std::optional<scenario::Scenario> sc;
    try {
      if (!r.scenario_text.empty()) sc = scenario::parse_scenario(r.scenario_text, r.scenario_name + ".yaml");
    } catch (const std::exception&) {}
    if (sc && sc->strategy.type == scenario::StrategyType::switching) switching = sc->strategy.switching;
    if (sc && scenario::is_fish(sc->strategy.type)) school_spacing = sc->strategy.fish.spacing;
    track = tracking_run(
        db.handle(), sc && sc->strategy.type == scenario::StrategyType::track_bearing ? &sc->strategy.track : nullptr);
    if (!track && f && f->dims() == 3) {
      surf = surface_run(db.handle(), *f);
      if (surf && sc)
        surf_scenario = std::move(sc);
      else if (surf)
        surf_scenario =
            scenario::parse_scenario(r.scenario_text, r.scenario_name + ".yaml");  // says why it does not parse
    }
  }
  ReportResult out;
  out.out_dir = out_dir.empty() ? (fs::path(db_path).parent_path() / "report").string() : out_dir;
  std::error_code ec;
  fs::create_directories(out.out_dir, ec);
  if (ec) throw std::runtime_error(out.out_dir + ": " + ec.message());
  const auto base = [&](const char* name) { return (fs::path(out.out_dir) / name).string(); };
  const int w = opts.width, h = opts.height;
  const MissionPictureOptions mo{w, h, opts.svg, opts.pdf, &out.layouts, r.marks};
  const auto picture = [&](const char* name, const std::function<void(cairo_t*, int, int)>& draw) {
    render(base(name), w, h, opts.svg, draw, out.files, opts.pdf, &out.layouts);
  };
  if (!track) {  // a tracking run's readings carry bearings; its field is not read
    picture("trajectories", [&](cairo_t* cr, int W, int H) { draw_trajectories(cr, W, H, r, f.get()); });
    picture("readings", [&](cairo_t* cr, int W, int H) { draw_readings(cr, W, H, r); });
    if (school_spacing && r.poses.size() >= 2)
      picture("spacing", [&](cairo_t* cr, int W, int H) { draw_spacing(cr, W, H, r, *school_spacing); });
  }
  if (!track && std::any_of(r.poses.begin(), r.poses.end(), [](const auto& kv) {
        return std::any_of(kv.second.begin(), kv.second.end(), [](const PosePoint& p) { return p.group != 0; });
      }))
    picture("groups", [&](cairo_t* cr, int W, int H) { draw_group_timeline(cr, W, H, r); });
  if (!r.estimates.empty()) {
    picture("covariance", [&](cairo_t* cr, int W, int H) { draw_group_series(cr, W, H, r, true, nullptr); });
    if (!track && !surf)
      picture("snr", [&](cairo_t* cr, int W, int H) {
        draw_group_series(cr, W, H, r, false, switching ? &*switching : nullptr);
      });
  }
  if (surf) {  // a 3D level-surface run (Ch. VII): the pictures and figures of an in-process episode
    for (auto& file : surface_pictures(*surf, *surf_scenario, out.out_dir,
                                       r.scenario_name + " (seed " + std::to_string(r.seed) + ")", mo))
      out.files.push_back(std::move(file));
  }
  if (track) {  // a tracking run (Sec. 6.4): the pictures and figures of an in-process episode
    for (auto& file :
         tracking_pictures(*track, out.out_dir, r.scenario_name + " (seed " + std::to_string(r.seed) + ")", mo))
      out.files.push_back(std::move(file));
  }
  out.summary = summarise(r, f.get());
  if (track) out.summary["tracking"] = tracking_summary(*track);
  if (surf) out.summary["surface"] = surface_summary(*surf, surf_scenario->strategy.surface.level);
  if (!f) out.summary["field"] = "not drawn: " + why;
  std::vector<std::string> pictures = out.files;
  out.summary["pictures"] = pictures;
  out.summary["database"] = recorder::to_json(integrity);
  out.text = text_of(out.summary, pictures);
  for (const auto& p : integrity.problems) out.text += "  ! database: " + p + "\n";
  const std::string sj = base("summary.json"), st = base("summary.txt");
  std::ofstream(sj) << out.summary.dump(2) << "\n";
  std::ofstream(st) << out.text;
  out.files.push_back(sj);
  out.files.push_back(st);
  return out;
}

}  // namespace swarm::report
