// `swarm compose`'s file parses as YAML, has one service per process, and every service's Cyclone
// config binds to its own interface and discovers the others by multicast on it (no unicast peers:
// a container's name resolves only once it runs). tests/containers runs the file under podman.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <regex>
#include <set>

#include "swarm/isolation/compose.hpp"
#include "swarm/isolation/cyclone_config.hpp"

using namespace swarm::isolation;

namespace {
std::string shipped() { return read_text_file(std::string(SWARM_SOURCE_DIR) + "/deploy/cyclonedds.xml"); }
std::set<std::string> peers_of(const std::string& xml) {
  std::set<std::string> p;
  const std::regex re(R"(<Peer address=\"([^\"]+)\")");
  for (auto it = std::sregex_iterator(xml.begin(), xml.end(), re); it != std::sregex_iterator(); ++it)
    p.insert((*it)[1]);
  return p;
}
}  // namespace

TEST(Compose, OneServicePerAgentPlusFieldServiceAndRecorderDiscoveringByMulticastOnTheirInterface) {
  ComposeOptions o;
  o.agents = 5;
  o.project = "swarm-test";
  o.dds_fragment = "<Internal><HeartbeatInterval>100ms</HeartbeatInterval></Internal>";
  const YAML::Node doc = YAML::Load(compose_yaml(o, shipped()));
  ASSERT_TRUE(doc["services"].IsMap());
  std::set<std::string> names;
  for (const auto& kv : doc["services"]) names.insert(kv.first.as<std::string>());
  std::set<std::string> expected{"recorder", "field-service"};
  for (int i = 0; i < 5; ++i) expected.insert("agent-" + std::to_string(i));
  EXPECT_EQ(names, expected);
  for (const auto& kv : doc["services"]) {
    const std::string name = kv.first.as<std::string>();
    const YAML::Node s = kv.second;
    const std::string xml = s["environment"]["CYCLONEDDS_URI"].as<std::string>();
    EXPECT_TRUE(peers_of(xml).empty()) << name << ": no unicast peers";
    EXPECT_NE(xml.find("<AllowMulticast>spdp</AllowMulticast>"), std::string::npos) << name << ": discovery only";
    EXPECT_NE(xml.find("<NetworkInterface name=\"eth0\" multicast=\"true\""), std::string::npos) << name;
    EXPECT_EQ(xml.rfind("<CycloneDDS", 0), 0u) << name << ": inline XML, as CYCLONEDDS_URI accepts";
    EXPECT_EQ(xml.find("<!--"), std::string::npos) << name << ": no comments in the environment";
    EXPECT_EQ(xml.substr(xml.size() - o.dds_fragment.size() - 1), "," + o.dds_fragment)
        << name << ": the run's heartbeat last";
    EXPECT_EQ(s["hostname"].as<std::string>(), name);
    EXPECT_EQ(s["container_name"].as<std::string>(), "swarm-test-" + name) << "one name under every compose tool";
    EXPECT_EQ(s["networks"][0].as<std::string>(), "swarm");
    const YAML::Node cmd = s["command"];
    ASSERT_TRUE(cmd.IsSequence());
    const std::string exe = cmd[0].as<std::string>();
    if (name == "recorder")
      EXPECT_EQ(exe, "swarm-recorder");
    else if (name == "field-service")
      EXPECT_EQ(exe, "swarm-field-service");
    else {
      EXPECT_EQ(exe, "swarm-agent");
      std::vector<std::string> argv;
      for (const auto& a : cmd) argv.push_back(a.as<std::string>());
      const auto id = std::find(argv.begin(), argv.end(), "--id");
      ASSERT_NE(id, argv.end());
      EXPECT_EQ("agent-" + *(id + 1), name) << "each agent service runs its own id";
    }
  }
  EXPECT_TRUE(doc["networks"]["swarm"]["internal"].as<bool>());
  EXPECT_EQ(doc["networks"]["swarm"]["name"].as<std::string>(), "swarm-test");
  // Exactly one service builds the image.
  int builds = 0;
  for (const auto& kv : doc["services"]) builds += kv.second["build"] ? 1 : 0;
  EXPECT_EQ(builds, 1);
}

TEST(Compose, ServicesStartInOrderAndShareTheScenarioAndRunFolder) {
  ComposeOptions o;
  o.agents = 2;
  const YAML::Node doc = YAML::Load(compose_yaml(o, shipped()));
  EXPECT_FALSE(doc["services"]["recorder"]["depends_on"]);
  EXPECT_EQ(doc["services"]["field-service"]["depends_on"][0].as<std::string>(), "recorder");
  EXPECT_EQ(doc["services"]["agent-1"]["depends_on"][0].as<std::string>(), "agent-0");
  // The world's first step waits for the recorder to hold every agent, as under `swarm run`.
  std::vector<std::string> field;
  for (const auto& a : doc["services"]["field-service"]["command"]) field.push_back(a.as<std::string>());
  EXPECT_NE(std::find(field.begin(), field.end(), "--wait-for-recorder"), field.end());
  for (const auto& kv : doc["services"]) {
    EXPECT_EQ(kv.second["volumes"][0].as<std::string>(), "./scenario.yaml:/swarm/scenario.yaml:ro");
    EXPECT_EQ(kv.second["volumes"][1].as<std::string>(), "./run:/swarm/run");
  }
}

// Compose reads a short-syntax volume "SOURCE:TARGET[:MODE]" as a bind mount only when SOURCE is
// a path (./, ../, /, ~); a bare word is the name of a volume, which must then be declared under
// the top-level `volumes:` (else `docker compose` refuses the file). The JSON schema cannot tell
// the two apart (both are strings), so this checks it.
TEST(Compose, EveryVolumeIsABindMountOfAPathOrADeclaredVolume) {
  for (const std::string scenario_file : {"scenario.yaml", "./scenario.yaml", "/abs/scenario.yaml"}) {
    ComposeOptions o;
    o.agents = 2;
    o.scenario_file = scenario_file;
    const YAML::Node doc = YAML::Load(compose_yaml(o, shipped()));
    for (const auto& kv : doc["services"]) {
      ASSERT_TRUE(kv.second["volumes"].IsSequence());
      for (const auto& v : kv.second["volumes"]) {
        const std::string spec = v.as<std::string>();
        const auto colon = spec.find(':');
        ASSERT_NE(colon, std::string::npos) << spec;
        const std::string source = spec.substr(0, colon);
        const std::string rest = spec.substr(colon + 1);
        const bool path = source.rfind("./", 0) == 0 || source.rfind("../", 0) == 0 || source.rfind('/', 0) == 0 ||
                          source.rfind('~', 0) == 0;
        const bool declared = doc["volumes"] && doc["volumes"][source];
        EXPECT_TRUE(path || declared) << kv.first << ": '" << spec << "' mounts a volume named '" << source
                                      << "' that the file does not declare";
        EXPECT_EQ(rest.rfind('/', 0), 0u) << spec << ": the target is an absolute path in the container";
        const auto mode = rest.find(':');
        if (mode != std::string::npos) {
          EXPECT_TRUE(rest.substr(mode + 1) == "ro" || rest.substr(mode + 1) == "rw") << spec;
        }
      }
    }
    EXPECT_EQ(doc["services"]["agent-0"]["volumes"][0].as<std::string>().rfind(
                  scenario_file.front() == '/' ? "/abs/" : "./", 0),
              0u);
  }
}

TEST(Compose, RefusesAnImpossibleAgentCount) {
  ComposeOptions o;
  o.agents = 0;
  EXPECT_THROW(compose_yaml(o, shipped()), std::invalid_argument);
}
