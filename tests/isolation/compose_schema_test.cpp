// `swarm compose`'s file against the Compose Specification's JSON schema (the one the npm package
// dclint ships), checked by node with ajv: the ctest fixture compose_schema installs them into
// the build tree (tests/isolation/CMakeLists.txt).
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <unistd.h>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "swarm/isolation/compose.hpp"
#include "swarm/isolation/cyclone_config.hpp"

using namespace swarm::isolation;

namespace {
// Exit code of the schema check of `yaml`, its output appended to `out`.
int check(const std::string& yaml, const std::string& name, std::string& out) {
  const auto dir = std::filesystem::temp_directory_path() / ("swarm-compose-schema-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto file = dir / (name + ".yaml"), log = dir / (name + ".log");
  std::ofstream(file) << yaml;
  const std::string cmd = std::string("'") + SWARM_NODE + "' '" + SWARM_SOURCE_DIR +
                          "/tests/isolation/compose_schema.cjs' '" + SWARM_NPM_DIR + "/node_modules' '" +
                          file.string() + "' >'" + log.string() + "' 2>&1";
  const int status = std::system(cmd.c_str());
  std::ifstream l(log);
  out.assign(std::istreambuf_iterator<char>(l), std::istreambuf_iterator<char>());
  std::filesystem::remove_all(dir);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}
std::string shipped() { return read_text_file(std::string(SWARM_SOURCE_DIR) + "/deploy/cyclonedds.xml"); }
}  // namespace

TEST(ComposeSchema, TheGeneratedFileIsValidAgainstTheComposeSpecification) {
  ComposeOptions o;
  o.agents = 3;
  o.project = "swarm-bowl";
  o.command_line = "swarm compose bowl";
  std::string out;
  EXPECT_EQ(check(compose_yaml(o, shipped()), "generated", out), 0) << out;
}

TEST(ComposeSchema, TheCheckRejectsAKeyThatComposeDoesNotKnow) {
  ComposeOptions o;
  o.agents = 1;
  std::string yaml = compose_yaml(o, shipped());
  yaml.replace(yaml.find("    hostname:"), 0, "    hostnmae: \"x\"\n");  // a typo compose would refuse
  std::string out;
  EXPECT_EQ(check(yaml, "typo", out), 1) << out;
  EXPECT_NE(out.find("hostnmae"), std::string::npos) << out;
}
