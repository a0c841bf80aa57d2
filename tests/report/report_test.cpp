// swarm report over seeded databases: the pictures exist, have the asked size and are not blank.
#include <cairo.h>
#include <gtest/gtest.h>
#include <sqlite3.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "swarm/recorder/run_database.hpp"
#include "swarm/report/mission.hpp"
#include "swarm/report/report.hpp"

namespace fs = std::filesystem;
using namespace swarm;
using recorder::RunDatabase;

namespace {

std::string scenario_text(const std::string& name = "bowl") {
  std::ifstream f(std::string(SWARM_SOURCE_DIR) + "/scenarios/" + name + ".yaml");
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

struct SeededRun {
  fs::path dir;
  // group: the recorded group's id (the protocol's ids carry the requesting agent in the high 32
  // bits); scenario: a shipped scenario's name, whose field and strategy the report reads.
  explicit SeededRun(bool with_groups, const std::string& scenario = "bowl", msg::GroupId group = 1,
                     msg::AgentId agents = 3) {
    dir = fs::temp_directory_path() / ("swarm-report-test-" + std::to_string(::getpid()) + "-" +
                                       std::to_string(std::chrono::steady_clock::now().time_since_epoch().count()));
    fs::create_directories(dir);
    RunDatabase db((dir / "run.db").string(), RunDatabase::Mode::Create, {});
    db.begin_run({scenario, scenario_text(scenario), 7, "swarm run bowl", "0.1.0", "Cyclone DDS 0.10.2", 1.0});
    // Three agents walk from (1,1) towards the source (10,10), in a group from step 10.
    for (msg::Step k = 0; k <= 30; ++k)
      for (msg::AgentId a = 0; a < agents; ++a) {
        msg::Pose p;
        p.agent_id = a;
        p.step = k;
        const double t = k / 30.0;
        p.position = Vec3(1 + 9 * t + 0.5 * std::cos(2.1 * a), 1 + 9 * t + 0.5 * std::sin(2.1 * a), 0);
        p.group_id = with_groups && k >= 10 ? group : 0;
        p.mode = p.group_id ? msg::Mode::Cooperative : msg::Mode::Individual;
        db.add(p);
        msg::Reading r;
        r.agent_id = a;
        r.step = k;
        r.deliver_step = k + 1;
        r.position = p.position;
        r.value = std::pow(p.position.x() - 10, 2) + 2 * std::pow(p.position.y() - 10, 2) + 3 * std::sin(k + a);
        db.add(r);
        if (with_groups && k >= 10 && a == 0) {
          msg::GroupEstimate e;
          e.group_id = group;
          e.step = k;
          e.value = r.value - 2;
          e.state = {e.value, 0, 0};
          e.covariance = {4.0 / (k - 9), 0, 0, 0, 1, 0, 0, 0, 1};
          e.snr = 0.1 * static_cast<double>(k);
          db.add(e);
        }
      }
    if (with_groups) {
      msg::GroupState g;
      g.group_id = group;
      g.members = {0, 1, 2};
      g.formed_step = 10;
      g.step = 10;
      db.add(g);
      msg::SwitchRequest s;
      s.agent_id = 0;
      s.step = 10;
      s.position = Vec3(4, 4, 0);
      s.from = msg::Mode::Individual;
      s.to = msg::Mode::Cooperative;
      db.add(s);
    }
    db.end_run(2.0, "done");
  }
  ~SeededRun() { fs::remove_all(dir); }
};

// Width, height and the variance of the grey levels of a PNG.
struct Png {
  int w = 0, h = 0;
  double variance = 0;
};
Png read_png(const std::string& path) {
  cairo_surface_t* s = cairo_image_surface_create_from_png(path.c_str());
  Png p;
  if (cairo_surface_status(s) == CAIRO_STATUS_SUCCESS) {
    p.w = cairo_image_surface_get_width(s);
    p.h = cairo_image_surface_get_height(s);
    const int stride = cairo_image_surface_get_stride(s);
    const unsigned char* d = cairo_image_surface_get_data(s);
    double sum = 0, sum2 = 0;
    for (int y = 0; y < p.h; ++y)
      for (int x = 0; x < p.w; ++x) {
        const auto px = *reinterpret_cast<const std::uint32_t*>(d + y * stride + 4 * x);
        const double g = (((px >> 16) & 255) + ((px >> 8) & 255) + (px & 255)) / 3.0;
        sum += g;
        sum2 += g * g;
      }
    const double n = static_cast<double>(p.w) * p.h;
    p.variance = sum2 / n - (sum / n) * (sum / n);
  }
  cairo_surface_destroy(s);
  return p;
}

bool has(const std::vector<std::string>& files, const std::string& name) {
  return std::any_of(files.begin(), files.end(), [&](const auto& f) { return fs::path(f).filename() == name; });
}

}  // namespace

TEST(Report, DrawsEveryPictureAtTheAskedSizeAndNoneIsBlank) {
  SeededRun run(true);
  const auto out = report::make_report(run.dir.string(), (run.dir / "pictures").string(), {640, 480, true});
  for (const char* name : {"trajectories", "readings", "covariance", "snr"}) {
    const std::string png = (run.dir / "pictures" / (std::string(name) + ".png")).string();
    ASSERT_TRUE(has(out.files, std::string(name) + ".png")) << name;
    EXPECT_TRUE(has(out.files, std::string(name) + ".svg")) << name;
    const Png p = read_png(png);
    EXPECT_EQ(p.w, 640) << name;
    EXPECT_EQ(p.h, 480) << name;
    EXPECT_GT(p.variance, 100.0) << name << " looks blank";
    EXPECT_GT(fs::file_size(run.dir / "pictures" / (std::string(name) + ".svg")), 1000u) << name;
  }
  EXPECT_TRUE(fs::exists(run.dir / "pictures" / "summary.json"));
  EXPECT_TRUE(fs::exists(run.dir / "pictures" / "summary.txt"));
}

TEST(Report, TheTrajectoryMapShowsTheFieldAndThePaths) {
  SeededRun run(false);
  const auto out = report::make_report((run.dir / "run.db").string(), "", {800, 600, false});
  EXPECT_EQ(fs::path(out.out_dir), run.dir / "report");  // default: beside the database
  const Png p = read_png((run.dir / "report" / "trajectories.png").string());
  EXPECT_EQ(p.w, 800);
  EXPECT_GT(p.variance, 300.0);                 // a contour map, not a white page
  EXPECT_FALSE(out.summary.contains("field"));  // the field was recreated from the stored scenario
}

TEST(Report, WithoutGroupsThereAreNoCovarianceOrSnrPictures) {
  SeededRun run(false);
  const auto out = report::make_report(run.dir.string(), "", {400, 300, false});
  EXPECT_TRUE(has(out.files, "trajectories.png"));
  EXPECT_TRUE(has(out.files, "readings.png"));
  EXPECT_FALSE(has(out.files, "covariance.png"));
  EXPECT_FALSE(has(out.files, "snr.png"));
  EXPECT_FALSE(has(out.files, "trajectories.svg"));
}

TEST(Report, SummarisesAgentsSwitchesAndGroups) {
  SeededRun run(true);
  const auto out = report::make_report(run.dir.string(), "", {400, 300, false});
  const auto& s = out.summary;
  EXPECT_EQ(s["scenario"], "bowl");
  EXPECT_EQ(s["seed"], 7);
  EXPECT_EQ(s["steps"], 30);
  ASSERT_EQ(s["agents"].size(), 3u);
  EXPECT_LT(s["agents"][0]["distance_to_source"].get<double>(), 1.0);
  EXPECT_EQ(s["switches"].size(), 1u);
  ASSERT_EQ(s["estimates"].size(), 1u);
  EXPECT_NEAR(s["estimates"][0]["final_covariance_trace"].get<double>(), 4.0 / 21 + 2, 1e-9);
  EXPECT_TRUE(s["recording"]["recorded_everything"].is_null());  // no loss check was run
  EXPECT_NE(out.text.find("run of bowl (seed 7): 30 steps, 3 agents, 1 switches"), std::string::npos) << out.text;
}

TEST(Report, TheGroupTimelineSaysWhoWasInWhichGroupFromWhenToWhenInAPictureAndTheJson) {
  SeededRun run(true);
  const auto out = report::make_report(run.dir.string(), "", {640, 480, false});
  ASSERT_TRUE(has(out.files, "groups.png"));
  EXPECT_GT(read_png((run.dir / "report" / "groups.png").string()).variance, 100.0) << "the timeline looks blank";
  const auto& t = out.summary["group_timeline"];
  ASSERT_EQ(t.size(), 3u) << t.dump();
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(t[i]["agent"], i);
    EXPECT_EQ(t[i]["group"], 1);
    EXPECT_EQ(t[i]["from_step"], 10);  // the seeded agents join at step 10 and stay to the end
    EXPECT_EQ(t[i]["to_step"], 30);
    EXPECT_EQ(t[i]["name"], out.summary["estimates"][0]["name"]);
  }
}

TEST(Report, WithoutGroupsThereIsNoGroupTimeline) {
  SeededRun run(false);
  const auto out = report::make_report(run.dir.string(), "", {400, 300, false});
  EXPECT_FALSE(has(out.files, "groups.png"));
  EXPECT_TRUE(out.summary["group_timeline"].empty());
}

TEST(Report, SaysWhenThereIsNoRunDatabase) {
  EXPECT_THROW(report::make_report("/nonexistent/run"), recorder::DatabaseError);
}

TEST(Report, AfterARunGivesTheLossCheckTheViolationCountAndThePictures) {
  SeededRun run(true);
  {
    std::ofstream f(run.dir / "recorder.report.json");
    f << R"({"completeness":{"recorded_everything":false,"missing":["1 of 34 swarm/pose samples from agent-2"],"unverified":[]}})";
  }
  const auto j = report::after_run(run.dir.string(), {400, 300, false});
  EXPECT_FALSE(j["recording"]["recorded_everything"].get<bool>());
  EXPECT_EQ(j["recording"]["missing"].size(), 1u);
  EXPECT_EQ(j["invariant_violations"], 0);
  EXPECT_EQ(j["pictures"].size(), 5u);  // trajectories, readings, groups, covariance, snr
  EXPECT_TRUE(j["errors"].empty()) << j["errors"].dump();
}

TEST(Report, AfterARunWithoutADatabaseSaysSoWithoutThrowing) {
  const auto j = report::after_run("/nonexistent/run");
  EXPECT_TRUE(j["invariant_violations"].is_null());
  EXPECT_EQ(j["errors"].size(), 1u);
}

namespace {
void sql(const fs::path& dir, const std::string& s) {
  RunDatabase db((dir / "run.db").string(), RunDatabase::Mode::Open);
  ASSERT_EQ(sqlite3_exec(db.handle(), s.c_str(), nullptr, nullptr, nullptr), SQLITE_OK);
}
}  // namespace

TEST(Report, AnIncompleteRunIsDrawnAndSaysItIsIncomplete) {
  SeededRun run(false);
  sql(run.dir, "UPDATE runs SET ended_wall_s = NULL");
  const auto out = report::make_report(run.dir.string(), "", {400, 300, false});
  EXPECT_FALSE(out.summary["database"]["finished"].get<bool>());
  EXPECT_NE(out.text.find("! database: incomplete: the run has no end-of-run marker"), std::string::npos) << out.text;
  EXPECT_TRUE(has(out.files, "trajectories.png"));
}

TEST(Report, ACovarianceThatDoesNotParseIsRefused) {
  SeededRun run(true);
  sql(run.dir, "UPDATE estimates SET covariance = '[1, 2' WHERE step = 12");
  try {
    (void)report::make_report(run.dir.string(), "", {400, 300, false});
    FAIL() << "reported a run whose covariance does not parse";
  } catch (const recorder::DatabaseError& e) {
    EXPECT_NE(std::string(e.what()).find("estimates.covariance"), std::string::npos) << e.what();
  }
}

TEST(Report, AfterARunWithoutItsEndMarkerTheRecordingSaysIncomplete) {
  SeededRun run(false);
  sql(run.dir, "UPDATE runs SET ended_wall_s = NULL");
  const auto j = report::after_run(run.dir.string(), {400, 300, false});
  EXPECT_FALSE(j["recording"]["integrity"]["finished"].get<bool>());
}

// ---- Figures fit for a paper: where the legend and the title go, names, units, marks, sizes ----

namespace {

const report::PictureLayout& layout_of(const report::ReportResult& r, const std::string& name) {
  for (const auto& l : r.layouts)
    if (l.name == name) return l;
  throw std::runtime_error("no layout for " + name);
}

bool has_text(const report::PictureLayout& l, const std::string& part) {
  return std::any_of(l.texts.begin(), l.texts.end(),
                     [&](const auto& t) { return t.text.find(part) != std::string::npos; });
}

// A PNG's pixels, read once.
struct Pixels {
  cairo_surface_t* s;
  explicit Pixels(const std::string& png) : s(cairo_image_surface_create_from_png(png.c_str())) {}
  ~Pixels() { cairo_surface_destroy(s); }
  Pixels(const Pixels&) = delete;
  Pixels& operator=(const Pixels&) = delete;
  // The grey level at (x, y); red_excess: how much redder than grey it is.
  double grey(int x, int y, double* red_excess = nullptr) const {
    const auto px = *reinterpret_cast<const std::uint32_t*>(cairo_image_surface_get_data(s) +
                                                            y * cairo_image_surface_get_stride(s) + 4 * x);
    const double r = (px >> 16) & 255, g = (px >> 8) & 255, b = px & 255;
    if (red_excess) *red_excess = r - (g + b) / 2;
    return (r + g + b) / 3;
  }
};

void add_event(const fs::path& dir, msg::Step step, const std::string& kind, const std::string& detail) {
  RunDatabase db((dir / "run.db").string(), RunDatabase::Mode::Open);
  msg::Event e;
  e.step = step;
  e.kind = kind;
  e.component = "launcher";
  e.detail = detail;
  db.add(e);
}

}  // namespace

namespace {
// The seeded group's announcements: formed at step 10, dissolved at step 30, each with its reason.
void add_group_reasons(const fs::path& dir) {
  RunDatabase db((dir / "run.db").string(), RunDatabase::Mode::Open);
  msg::GroupState formed;
  formed.group_id = 1;
  formed.epoch = 1;
  formed.members = {0, 1, 2};
  formed.formed_step = 10;
  formed.step = 10;
  formed.change = "formed";
  formed.reason = "N_min 3 (N > 2.6756)";
  db.add(formed);
  for (msg::AgentId a = 0; a < 3; ++a) {  // every member announces the end: one label
    msg::GroupState end = formed;
    end.step = 30;
    end.dissolved = true;
    end.change = "dissolved";
    end.reason = "SNR back-switch (Alg. 6.2.1)";
    end.members = {a};
    db.add(end);
  }
}
}  // namespace

TEST(Report, TheGroupTimelineSaysWhyEachGroupFormedAndDissolvedInThePictureAndTheJson) {
  SeededRun run(true);
  add_group_reasons(run.dir);
  const auto out = report::make_report(run.dir.string(), "", {640, 480, false, false});
  const auto& c = out.summary["group_changes"];
  ASSERT_EQ(c.size(), 2u) << c.dump();
  EXPECT_EQ(c[0]["change"], "formed");
  EXPECT_EQ(c[0]["step"], 10);
  EXPECT_EQ(c[0]["reason"], "N_min 3 (N > 2.6756)");
  EXPECT_EQ(c[1]["change"], "dissolved");
  EXPECT_EQ(c[1]["step"], 30);
  EXPECT_EQ(c[1]["reason"], "SNR back-switch (Alg. 6.2.1)");
  const auto& l = layout_of(out, "groups");
  EXPECT_TRUE(has_text(l, "formed: N_min 3 (N > 2.6756)"));
  EXPECT_TRUE(has_text(l, "dissolved: SNR back-switch (Alg. 6.2.1)"));
  ASSERT_EQ(l.plots.size(), 1u);
  for (const auto& t : l.texts)
    EXPECT_TRUE(t.box.inside(l.width, l.height)) << "\"" << t.text << "\" leaves the picture";
  // At 300 pixels the labels are cut short, still inside the plot.
  const auto narrow = report::make_report(run.dir.string(), "", {300, 260, false, false});
  const auto& n = layout_of(narrow, "groups");
  for (const auto& t : n.texts)
    EXPECT_TRUE(t.box.inside(n.width, n.height)) << "\"" << t.text << "\" leaves the picture";
}

TEST(Report, InARunWithGroupsEachTrajectorySegmentHasItsGroupsColourAndGreyWhenAlone) {
  SeededRun run(true);  // individual for steps 0-9, group 1 from step 10
  const auto out = report::make_report(run.dir.string(), "", {800, 600, false, false});
  const auto& l = layout_of(out, "trajectories");
  EXPECT_TRUE(has_text(l, "individual exploration"));
  EXPECT_TRUE(has_text(l, out.summary["estimates"][0]["name"].get<std::string>()));
  EXPECT_FALSE(has_text(l, "agent 0")) << "a group run's map is coloured by group, not by agent";
  ASSERT_EQ(l.plots.size(), 1u);
  // Agent 0 of the seeded run walks along (1.5 + 9t, 1 + 9t), t = k / 30: halfway between two
  // steps alone its path is grey, halfway between two steps in group 1 it is blue (the first
  // group's colour; palette 0).
  const Pixels png((run.dir / "report" / "trajectories.png").string());
  const auto rgb = [&](double t) {
    const double x = l.plots[0].X(1.5 + 9 * t), y = l.plots[0].Y(1 + 9 * t);
    const auto px = *reinterpret_cast<const std::uint32_t*>(
        cairo_image_surface_get_data(png.s) + static_cast<int>(y) * cairo_image_surface_get_stride(png.s) +
        4 * static_cast<int>(x));
    return std::array<double, 3>{static_cast<double>((px >> 16) & 255), static_cast<double>((px >> 8) & 255),
                                 static_cast<double>(px & 255)};
  };
  const auto alone = rgb(3.5 / 30), grouped = rgb(19.5 / 30);
  EXPECT_LT(std::abs(alone[2] - alone[0]), 30) << "not grey: " << alone[0] << ", " << alone[1] << ", " << alone[2];
  EXPECT_GT(grouped[2] - grouped[0], 60) << "not blue: " << grouped[0] << ", " << grouped[1] << ", " << grouped[2];
}

TEST(ReportFigures, TheLegendDoesNotCoverTheSourceOrTheFinalPositions) {
  SeededRun run(false);  // the agents end at the source (10, 10), the top right of the data
  const auto out = report::make_report(run.dir.string(), "", {800, 600, false, false});
  const auto& l = layout_of(out, "trajectories");
  ASSERT_EQ(l.plots.size(), 1u);
  ASSERT_EQ(l.legends.size(), 1u);
  const auto& plot = l.plots[0];
  const auto& box = l.legends[0];
  const auto& agents = out.summary["agents"];
  for (const auto& a : agents) {
    const auto& p = a["final_position"];
    EXPECT_FALSE(box.contains(plot.X(p[0].get<double>()), plot.Y(p[1].get<double>()))) << a.dump();
  }
  const double sx = plot.X(10), sy = plot.Y(10);
  EXPECT_FALSE(box.contains(sx, sy));
  // And the source's star is there to be seen in the picture: red at its centre.
  double red = 0;
  Pixels((run.dir / "report" / "trajectories.png").string()).grey(static_cast<int>(sx), static_cast<int>(sy), &red);
  EXPECT_GT(red, 80) << "no red star at the source";
}

TEST(ReportFigures, AtWidth500NoTitleOrLabelIsCutOff) {
  SeededRun run(true, "thesis-6.3.2-mu1.3");  // the longest legends: requests, cooperation, threshold
  const auto out = report::make_report(run.dir.string(), "", {500, 400, false, false});
  for (const auto& l : out.layouts) {
    ASSERT_FALSE(l.texts.empty()) << l.name;
    for (const auto& t : l.texts)
      EXPECT_TRUE(t.box.inside(l.width, l.height)) << l.name << ": \"" << t.text << "\" leaves the picture";
    for (const auto& b : l.legends)
      EXPECT_TRUE(b.inside(l.width, l.height)) << l.name << ": the legend leaves the picture";
    // In the picture itself: ink in the title band, none in its outermost columns.
    const Pixels png((run.dir / "report" / (l.name + ".png")).string());
    int dark = 0, edge = 0;
    for (int y = 0; y < 40; ++y)
      for (int x = 0; x < l.width; ++x) {
        const bool ink = png.grey(x, y) < 128;
        dark += ink;
        edge += ink && (x < 3 || x >= l.width - 3);
      }
    EXPECT_GT(dark, 50) << l.name << ": no title";
    EXPECT_EQ(edge, 0) << l.name << ": the title runs off the picture";
  }
}

TEST(ReportFigures, GroupsAreNamedByWhoFormedThemAndWhenInPicturesAndJson) {
  const msg::GroupId id = (3ull << 32) | 1;  // 12884901889: agent 3's first request
  SeededRun run(true, "bowl", id);
  const auto out = report::make_report(run.dir.string(), "", {640, 480, false, false});
  ASSERT_EQ(out.summary["estimates"].size(), 1u);
  EXPECT_EQ(out.summary["estimates"][0]["name"], "group of agent 3 @ step 10");
  EXPECT_EQ(out.summary["estimates"][0]["leader"], 3);
  EXPECT_EQ(out.summary["estimates"][0]["group"], id);  // the id stays, for queries
  for (const char* name : {"readings", "covariance", "snr"}) {
    const auto& l = layout_of(out, name);
    EXPECT_TRUE(has_text(l, "group of agent 3 @ step 10")) << name;
    EXPECT_FALSE(has_text(l, "12884901889")) << name;
  }
}

TEST(ReportFigures, TheSnrPlotHasItsUnitItsOwnRangeAndTheSwitchingThreshold) {
  // A switching run (mu = 1.3, r_c = 20): cooperation from step 10, SNR 0.1 k, so the reference
  // at step 30 is 3.0 and the threshold 3.9.
  SeededRun run(true, "thesis-6.3.2-mu1.3");
  const auto out = report::make_report(run.dir.string(), "", {800, 600, false, false});
  const auto& l = layout_of(out, "snr");
  ASSERT_EQ(l.plots.size(), 1u);
  EXPECT_GT(l.plots[0].y0, 0.5) << "the axis starts at a false 0";
  EXPECT_GE(l.plots[0].y1, 3.9) << "the threshold is above the plot";
  EXPECT_TRUE(has_text(l, "(dB)"));
  EXPECT_TRUE(has_text(l, "threshold 1.3 x SNR(T_s + 20)"));
}

TEST(ReportFigures, FaultsAreMarkedOnEveryPlotOverSteps) {
  SeededRun run(true);
  add_event(run.dir, 15, "fault_injected", R"({"fault":"partition","index":0,"agents":[0,1]})");
  add_event(run.dir, 20, "fault_ended", R"({"fault":"window_end","index":0,"of":"partition"})");
  add_event(run.dir, 25, "fault_injected", R"({"fault":"kill","index":1,"target":"agent-2","process":"agent-2"})");
  const auto out = report::make_report(run.dir.string(), "", {800, 600, false, false});
  for (const char* name : {"readings", "covariance", "snr"}) {
    const auto& l = layout_of(out, name);
    EXPECT_TRUE(has_text(l, "partition 0,1")) << name;
    EXPECT_TRUE(has_text(l, "kill agent-2")) << name;
    EXPECT_TRUE(has_text(l, "fault window")) << name;
  }
}

TEST(ReportFigures, TheTrajectoryMapIsAFewHundredKilobytesAndHasAPdf) {
  SeededRun run(false);
  const auto out = report::make_report(run.dir.string(), "", {1000, 750, true, true});
  const auto svg = run.dir / "report" / "trajectories.svg", pdf = run.dir / "report" / "trajectories.pdf";
  ASSERT_TRUE(fs::exists(svg));
  EXPECT_LT(fs::file_size(svg), 400u * 1024) << "the contour map is not simplified";
  ASSERT_TRUE(fs::exists(pdf));
  std::ifstream f(pdf);
  std::string magic(4, '\0');
  f.read(magic.data(), 4);
  EXPECT_EQ(magic, "%PDF");
  EXPECT_GT(fs::file_size(pdf), 2000u);
  // The field has a colour bar and labelled contours.
  const auto& l = layout_of(out, "trajectories");
  EXPECT_TRUE(has_text(l, "field value z"));
}

TEST(ReportFigures, ADimensionalRunHasNoSourceOrSwitchLegendThatDoesNotApply) {
  SeededRun run(false, "thesis-7.4-cylinder");  // a 3D field: no source to seek, no switches
  const auto out = report::make_report(run.dir.string(), "", {800, 600, false, false});
  const auto& l = layout_of(out, "trajectories");
  EXPECT_FALSE(has_text(l, "source"));
  EXPECT_FALSE(has_text(l, "switch"));
  EXPECT_FALSE(has_text(l, "request"));
  EXPECT_TRUE(has_text(l, "agent 0"));
}

namespace {

// A pair tracks a target moving along +x; a second, short-lived pair's estimate diverges far away.
tracking::TrackEpisode diverging_episode() {
  tracking::TrackEpisode e;
  for (std::uint64_t k = 0; k < 40; ++k) {
    tracking::TrackStep s;
    s.k = k;
    const double tx = 3 + 0.1 * static_cast<double>(k);
    s.targets = {tracking::Vec4(tx, 3, 0.1, 0)};
    s.agents = {Vec2(tx - 2, 2), Vec2(tx - 2, 4)};
    tracking::GroupState g;
    g.id = 0;
    g.members = {0, 1};
    g.centre = Vec2(tx - 2, 3);
    g.estimate = tracking::Vec4(tx + 0.2, 3.1, 0.09, 0.0);
    g.distance = 2;
    s.groups.push_back(g);
    if (k < 5) {  // the short-lived pair: its estimate runs off to (500, -400)
      tracking::GroupState d = g;
      d.id = 1;
      d.centre = Vec2(tx - 1, 1);
      d.estimate = tracking::Vec4(100.0 * static_cast<double>(k), -80.0 * static_cast<double>(k), 5, 5);
      s.groups.push_back(d);
    }
    e.distance.push_back(2);
    e.position_error.push_back(0.2);
    e.speed_estimate.push_back(0.09);
    e.steps.push_back(std::move(s));
  }
  e.merge_steps = {5};
  return e;
}

}  // namespace

TEST(ReportFigures, TheTrackingViewIsNotSetByADivergedEstimateAndHasALegendAndFig33) {
  const fs::path dir = fs::temp_directory_path() / ("swarm-report-track-" + std::to_string(::getpid()));
  std::vector<report::PictureLayout> layouts;
  report::MissionPictureOptions o;
  o.layouts = &layouts;
  o.marks = {{12, -1, false, "kill agent-1"}, {20, 30, true, "pause field_service"}};
  const auto files = report::tracking_pictures(diverging_episode(), dir.string(), "pair", o);
  EXPECT_TRUE(has(files, "tracking_speed.png"));  // Fig. 33: the estimated target speed
  const report::PictureLayout* paths = nullptr;
  for (const auto& l : layouts)
    if (l.name == "tracking_paths") paths = &l;
  ASSERT_NE(paths, nullptr);
  ASSERT_EQ(paths->plots.size(), 1u);
  const auto& p = paths->plots[0];
  EXPECT_LT(p.x1 - p.x0, 40.0) << "the axes follow the diverged estimate to x = 400";
  EXPECT_LT(p.y1 - p.y0, 40.0);
  EXPECT_GT(p.x1, 6.9);  // the target's path is in view
  EXPECT_TRUE(has_text(*paths, "agents at the end"));
  EXPECT_TRUE(has_text(*paths, "merge"));
  EXPECT_TRUE(has_text(*paths, "off the view"));
  for (const auto& l : layouts)  // the faults on every plot over steps
    if (l.name != "tracking_paths") {
      EXPECT_TRUE(has_text(l, "kill agent-1")) << l.name;
      EXPECT_TRUE(has_text(l, "pause field_service")) << l.name;
    }
  fs::remove_all(dir);
}

TEST(ReportFigures, SixAgentsReadingsShowEachAgentsRunningMean) {
  SeededRun run(false, "thesis-7.4-cylinder", 1, 6);
  const auto out = report::make_report(run.dir.string(), "", {800, 600, false, false});
  const auto& l = layout_of(out, "readings");
  EXPECT_TRUE(has_text(l, "agent 5"));
  EXPECT_TRUE(has_text(l, "9-step mean"));
}

TEST(ReportFigures, AFishSchoolGetsItsSpacingAlongTheLineFig10) {
  SeededRun run(false, "thesis-5.4-eight", 1, 4);
  const auto out = report::make_report(run.dir.string(), "", {800, 600, false, false});
  EXPECT_TRUE(has(out.files, "spacing.png"));
  const auto& l = layout_of(out, "spacing");
  EXPECT_TRUE(has_text(l, "agents 0-1"));
  EXPECT_TRUE(has_text(l, "agents 2-3"));
  EXPECT_TRUE(has_text(l, "spacing a"));
  SeededRun gradient(false);  // not a school: no spacing picture
  EXPECT_FALSE(has(report::make_report(gradient.dir.string(), "", {400, 300, false, false}).files, "spacing.png"));
}

TEST(ReportFigures, ReadingsThatSpanDecadesGetALogAxis) {
  SeededRun run(false);  // from about 160 at the start to below 1 at the source
  sql(run.dir, "UPDATE readings SET value = abs(value) + 0.05");  // positive: a log axis can show them
  const auto out = report::make_report(run.dir.string(), "", {800, 600, false, false});
  EXPECT_TRUE(layout_of(out, "readings").plots.at(0).log_y);
  EXPECT_TRUE(has_text(layout_of(out, "readings"), "log scale"));
}

TEST(ReportFigures, AGroupsReadableNameSaysWhoFormedItAndWhen) {
  EXPECT_EQ(report::readable_group_name((3ll << 32) | 1, 40), "group of agent 3 @ step 40");
  EXPECT_EQ(report::readable_group_name((12ll << 32) | (1 << 16) | 2, -1), "group of agent 12");
  EXPECT_EQ(report::readable_group_name(2, 0), "group 2 @ step 0");  // a tracking pair
}

TEST(ReportFigures, RequestsAndSwitchesAreMarkedApartAndTheCentresPathDrawn) {
  SeededRun run(true);  // a request at step 10, the group's estimates (and centre) from step 10
  const auto out = report::make_report(run.dir.string(), "", {800, 600, false, false});
  for (const char* name : {"trajectories", "readings"}) {
    EXPECT_TRUE(has_text(layout_of(out, name), "request to cooperate")) << name;
    EXPECT_TRUE(has_text(layout_of(out, name), "cooperation starts")) << name;
  }
  EXPECT_TRUE(has_text(layout_of(out, "trajectories"), "formation centre"));  // Fig. 20's black line
}

TEST(Report, ReasonsThatWouldOverlapOnOneRowAreNumberedThereAndListedUnderThePlot) {
  // Agent 0 is the lowest member of three groups one after the other, a few steps apart: their
  // reasons would be written over each other on its row.
  SeededRun run(false);
  {
    RunDatabase db((run.dir / "run.db").string(), RunDatabase::Mode::Open);
    for (msg::GroupId g = 1; g <= 3; ++g) {
      const auto from = static_cast<msg::Step>(4 + 7 * g), to = from + 4;
      msg::GroupState formed;
      formed.group_id = g;
      formed.epoch = 1;
      formed.members = {0, 1};
      formed.formed_step = from;
      formed.step = from;
      formed.change = "formed";
      formed.reason = "N_min 2 (N > 1.50" + std::to_string(g) + "; sigma 1.1, |dz| 2.3; eq. (102) exact)";
      db.add(formed);
      msg::GroupState end = formed;
      end.step = to;
      end.dissolved = true;
      end.change = "dissolved";
      end.reason = "SNR back-switch " + std::to_string(g) + " (Alg. 6.2.1)";
      db.add(end);
    }
  }
  for (int g = 1; g <= 3; ++g) {
    const int from = 4 + 7 * g;
    sql(run.dir, "UPDATE poses SET group_id = " + std::to_string(g) +
                     ", mode = 'cooperative' WHERE agent_id IN (0, 1) AND step BETWEEN " + std::to_string(from) +
                     " AND " + std::to_string(from + 4));
  }
  const auto out = report::make_report(run.dir.string(), "", {640, 480, false, false});
  ASSERT_EQ(out.summary["group_changes"].size(), 6u) << out.summary["group_changes"].dump();
  const auto& l = layout_of(out, "groups");
  std::vector<const report::TextLayout*> reasons;
  for (const auto& t : l.texts)
    if (t.text.find("formed: ") != std::string::npos || t.text.find("dissolved: ") != std::string::npos)
      reasons.push_back(&t);
  ASSERT_EQ(reasons.size(), 6u);  // each reason once, whole
  for (int g = 1; g <= 3; ++g) {
    EXPECT_TRUE(has_text(l, "formed: N_min 2 (N > 1.50" + std::to_string(g)));
    EXPECT_TRUE(has_text(l, "dissolved: SNR back-switch " + std::to_string(g)));
  }
  EXPECT_TRUE(has_text(l, "[1]"));
  EXPECT_TRUE(has_text(l, "[6]"));
  for (std::size_t i = 0; i < reasons.size(); ++i) {
    const report::Box& a = reasons[i]->box;
    EXPECT_TRUE(a.inside(l.width, l.height)) << reasons[i]->text;
    // Listed under the plot.
    EXPECT_GT(a.y, l.plots[0].area.y + l.plots[0].area.h) << reasons[i]->text;
    for (std::size_t j = 0; j < i; ++j) {
      const report::Box& b = reasons[j]->box;
      EXPECT_FALSE(a.x < b.x + b.w && b.x < a.x + a.w && a.y < b.y + b.h && b.y < a.y + a.h)
          << "\"" << reasons[i]->text << "\" overlaps \"" << reasons[j]->text << "\"";
    }
  }
}
