// `swarm reproduce` as a user runs it (the CI's short mode, `--only 6.3.2 --seeds 5`): its exit
// code follows the table, REPORT.md's table has one row per reference check with the verdicts of
// reproduce.json, and index.html, rendered by headless Chromium, shows every picture.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <regex>
#include <sstream>

#include "swarm/thesis/reference.hpp"
#include "swarm_process.hpp"

using namespace swarm;
using namespace swarm::testing;
using namespace std::chrono_literals;
using nlohmann::json;

namespace {

std::string read(const std::string& path) {
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

int swarm_reproduce(const std::vector<std::string>& args, const std::string& out_file) {
  std::vector<std::string> argv = {bin("swarm"), "reproduce"};
  argv.insert(argv.end(), args.begin(), args.end());
  Child c = Child::start(argv, out_file);
  return c.wait(240s);
}

struct Images {
  int total = -1, loaded = -1;
  std::string broken;
};

// Renders `page` (a file in the report's folder) in headless Chromium with a script that counts
// the images that loaded (complete, with a natural width) once the page's load event has fired.
Images render(const std::string& dir, const std::string& page) {
  std::string html = read(dir + "/" + page);
  const std::string probe =
      "<script>window.addEventListener('load', () => {"
      "const all = Array.from(document.images);"
      "const broken = all.filter(i => !i.complete || i.naturalWidth === 0).map(i => i.getAttribute('src'));"
      "const p = document.createElement('pre'); p.id = 'image-check';"
      "p.textContent = 'images=' + all.length + ' loaded=' + (all.length - broken.length) + ' broken=' + broken.join(',') + ';';"
      "document.body.appendChild(p); });</script>";
  const auto at = html.rfind("</body>");
  EXPECT_NE(at, std::string::npos) << page << " has no </body>";
  html.insert(at == std::string::npos ? html.size() : at, probe);
  const std::string checked = dir + "/check-" + page;
  std::ofstream(checked) << html;
  const std::string dom = dir + "/dom.txt";
  const std::string cmd = "chromium --headless --no-sandbox --disable-gpu --no-first-run --user-data-dir=" + dir +
                          "/chromium-profile --virtual-time-budget=20000 --dump-dom file://" + checked + " > " + dom +
                          " 2> " + dir + "/chromium.err";
  EXPECT_EQ(std::system(cmd.c_str()), 0) << read(dir + "/chromium.err");
  Images r;
  std::smatch m;
  const std::string text = read(dom);
  if (std::regex_search(text, m, std::regex("images=(\\d+) loaded=(\\d+) broken=([^;]*);"))) {
    r.total = std::stoi(m[1]);
    r.loaded = std::stoi(m[2]);
    r.broken = m[3];
  }
  return r;
}

// REPORT.md's table rows: the cells of each line between the header's separator and the blank line.
std::vector<std::vector<std::string>> table_rows(const std::string& md) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream in(md);
  std::string line;
  bool in_table = false;
  while (std::getline(in, line)) {
    if (line.rfind("|---", 0) == 0) {
      in_table = true;
      continue;
    }
    if (!in_table) continue;
    if (line.empty() || line[0] != '|') break;
    std::vector<std::string> cells;
    std::string cell;
    for (std::size_t i = 1; i < line.size(); ++i) {
      if (line[i] == '\\' && i + 1 < line.size() && line[i + 1] == '|') {
        cell += '|';
        ++i;
      } else if (line[i] == '|') {
        cells.push_back(
            cell.substr(cell.find_first_not_of(' ') == std::string::npos ? 0 : cell.find_first_not_of(' ')));
        while (!cells.back().empty() && cells.back().back() == ' ') cells.back().pop_back();
        cell.clear();
      } else {
        cell += line[i];
      }
    }
    rows.push_back(cells);
  }
  return rows;
}

}  // namespace

TEST(SwarmReproduce, OneSectionGivesTheTableOfItsChecksAndAPageWhosePicturesAllLoad) {
  const std::string dir = fresh_dir("reproduce");
  std::filesystem::create_directories(dir);
  const std::string out = dir + "/report";
  const int rc =
      swarm_reproduce({"--only", "6.3.2", "--seeds", "5", "--out", out, "--json", "--quiet"}, dir + "/stdout.json");
  const json j = json::parse(read(dir + "/stdout.json"), nullptr, false);
  ASSERT_FALSE(j.is_discarded()) << read(dir + "/stdout.json");
  EXPECT_EQ(rc, j["passed"].get<bool>() ? 0 : 1) << "exit code 1 exactly when an experiment is outside its tolerance";
  ASSERT_EQ(j["experiments"].size(), 2u);
  EXPECT_EQ(j, json::parse(read(out + "/reproduce.json"))) << "--json prints reproduce.json";

  // The table: one row per check of the two experiments, in order, with the JSON's verdicts.
  const auto rows = table_rows(read(out + "/REPORT.md"));
  std::size_t k = 0, figures = 0;
  for (const auto& e : j["experiments"]) {
    EXPECT_EQ(e["failed"].get<int>(), 0) << e["errors"].dump();
    EXPECT_EQ(e["run"]["error"].get<std::string>(), "") << e["id"];
    const auto* ref = thesis::by_scenario(e["scenario"].get<std::string>());
    ASSERT_NE(ref, nullptr);
    ASSERT_EQ(e["checks"].size(), ref->checks.size());
    bool all = true;
    for (std::size_t c = 0; c < ref->checks.size(); ++c, ++k) {
      ASSERT_LT(k, rows.size());
      const auto& row = rows[k];
      ASSERT_EQ(row.size(), 8u) << "experiment, scenario, thesis, measure, swarm, tolerance, verdict, note";
      EXPECT_EQ(row[0], ref->id);
      EXPECT_EQ(row[2], ref->checks[c].thesis);
      EXPECT_EQ(row[3], thesis::metric_name(ref->checks[c].metric));
      const auto& jc = e["checks"][c];
      const bool pass = jc["pass"].get<bool>();
      EXPECT_EQ(row[6], ref->checks[c].informational ? "-" : pass ? "pass" : "FAIL") << row[2];
      EXPECT_NE(row[4].find_first_of("0123456789"), std::string::npos) << "a measured value: " << row[4];
      all = all && pass;
    }
    EXPECT_EQ(e["passed"].get<bool>(), all);
    for (const auto& f : e["figures"]) {
      ASSERT_TRUE(f["file"].is_string()) << e["id"] << ": no " << f["picture"] << " from the run";
      ++figures;
    }
  }
  EXPECT_EQ(k, rows.size()) << "no other rows";
  EXPECT_GE(figures, 5u) << "Fig. 20-24";

  // The page in a browser: every picture loads.
  const Images ok = render(out, "index.html");
  EXPECT_EQ(ok.total, static_cast<int>(figures));
  EXPECT_EQ(ok.loaded, ok.total) << "broken: " << ok.broken;

  // And the check sees a picture that does not load.
  const std::string first = j["experiments"][0]["figures"][0]["file"].get<std::string>();
  std::filesystem::rename(out + "/" + first, out + "/" + first + ".moved");
  const Images missing = render(out, "index.html");
  EXPECT_EQ(missing.total, static_cast<int>(figures));
  EXPECT_EQ(missing.loaded, ok.total - 1);
  EXPECT_EQ(missing.broken, first);
  std::filesystem::remove_all(dir);
}

TEST(SwarmReproduce, BadFlagsExitTwoBeforeAnythingRuns) {
  const std::string dir = fresh_dir("reproduce-flags");
  std::filesystem::create_directories(dir);
  EXPECT_EQ(swarm_reproduce({"--only", "6.9", "--out", dir + "/a"}, dir + "/1.txt"), 2);
  EXPECT_FALSE(std::filesystem::exists(dir + "/a")) << "nothing written for a bad --only";
  EXPECT_EQ(swarm_reproduce({"--seeds", "0", "--out", dir + "/b"}, dir + "/2.txt"), 2);
  EXPECT_EQ(swarm_reproduce({"--only", "6.3.2"}, dir + "/3.txt"), 2) << "--out is required";
  std::filesystem::remove_all(dir);
}
