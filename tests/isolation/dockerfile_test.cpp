// deploy/Dockerfile, checked as far as possible without a Docker engine: known instructions,
// a Debian 12 base, COPY sources that exist, the project's install script, and build targets that
// are CMake targets of this tree.
#include <gtest/gtest.h>

#include <filesystem>
#include <regex>
#include <set>
#include <sstream>

#include "swarm/isolation/cyclone_config.hpp"

namespace fs = std::filesystem;
using swarm::isolation::read_text_file;

namespace {
struct Instruction {
  std::string keyword;
  std::string args;
  int line = 0;
};

// Dockerfile syntax: comments, line continuations with a trailing backslash, KEYWORD ARGS.
std::vector<Instruction> parse(const std::string& text) {
  std::vector<Instruction> out;
  std::istringstream in(text);
  std::string line, pending;
  int n = 0, start = 0;
  while (std::getline(in, line)) {
    ++n;
    const auto first = line.find_first_not_of(" \t");
    if (first == std::string::npos) continue;
    if (line[first] == '#') continue;
    if (pending.empty()) start = n;
    std::string body = line.substr(first);
    const bool more = !body.empty() && body.back() == '\\';
    if (more) body.pop_back();
    pending += body + " ";
    if (more) continue;
    std::istringstream s(pending);
    Instruction i;
    s >> i.keyword;
    std::getline(s, i.args);
    i.line = start;
    out.push_back(i);
    pending.clear();
  }
  EXPECT_TRUE(pending.empty()) << "the Dockerfile ends inside a continued line";
  return out;
}

std::set<std::string> cmake_targets(const fs::path& root) {
  std::set<std::string> t;
  const std::regex re(R"(add_(executable|library)\(\s*([A-Za-z0-9_.-]+))");
  for (const auto& e : fs::recursive_directory_iterator(root)) {
    if (e.path().filename() != "CMakeLists.txt") continue;
    if (e.path().string().find("/build/") != std::string::npos) continue;
    const std::string text = read_text_file(e.path().string());
    for (auto it = std::sregex_iterator(text.begin(), text.end(), re); it != std::sregex_iterator(); ++it)
      t.insert((*it)[2]);
  }
  return t;
}
}  // namespace

TEST(Dockerfile, IsDebian12WithKnownInstructionsAndExistingSources) {
  const fs::path root = SWARM_SOURCE_DIR;
  const auto ins = parse(read_text_file((root / "deploy/Dockerfile").string()));
  ASSERT_FALSE(ins.empty());
  const std::set<std::string> known{"FROM", "RUN",     "CMD",        "LABEL",       "EXPOSE", "ENV",
                                    "ADD",  "COPY",    "ENTRYPOINT", "VOLUME",      "USER",   "WORKDIR",
                                    "ARG",  "ONBUILD", "STOPSIGNAL", "HEALTHCHECK", "SHELL"};
  for (const auto& i : ins)
    EXPECT_TRUE(known.count(i.keyword)) << "line " << i.line << ": unknown instruction " << i.keyword;
  EXPECT_EQ(ins.front().keyword, "FROM");
  EXPECT_TRUE(std::regex_search(ins.front().args, std::regex(R"(debian:(12|bookworm))"))) << ins.front().args;
  bool installs = false, builds = false;
  const auto targets = cmake_targets(root);
  for (const auto& i : ins) {
    if (i.keyword == "COPY" && i.args.find('[') == std::string::npos) {
      std::istringstream s(i.args);
      std::vector<std::string> words;
      for (std::string w; s >> w;)
        if (w.rfind("--", 0) != 0) words.push_back(w);
      ASSERT_GE(words.size(), 2u) << "line " << i.line;
      for (std::size_t k = 0; k + 1 < words.size(); ++k)
        EXPECT_TRUE(fs::exists(root / words[k]))
            << "line " << i.line << ": COPY source " << words[k] << " does not exist";
    }
    if (i.keyword == "RUN" && i.args.find("install-deps.sh") != std::string::npos) installs = true;
    if (i.keyword == "RUN" && i.args.find("--target") != std::string::npos) {
      builds = true;
      std::istringstream s(i.args.substr(i.args.find("--target") + 8));
      for (std::string w; s >> w && w != "&&";)
        EXPECT_TRUE(targets.count(w)) << "line " << i.line << ": no CMake target " << w;
    }
    if (i.keyword == "CMD" || i.keyword == "ENTRYPOINT" || i.keyword == "VOLUME")
      if (i.args.find('[') != std::string::npos)
        EXPECT_TRUE(std::regex_match(i.args, std::regex(R"(\s*\[\s*"[^"]*"(\s*,\s*"[^"]*")*\s*\]\s*)")))
            << "line " << i.line << ": bad JSON form " << i.args;
  }
  EXPECT_TRUE(installs) << "the image installs its packages with deploy/install-deps.sh";
  EXPECT_TRUE(builds) << "the image builds the processes";
  EXPECT_TRUE(fs::exists(root / "deploy/install-deps.sh"));
}
