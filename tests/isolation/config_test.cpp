// The Cyclone DDS config of an isolated process is the shipped one with interface, peers and the
// participant-index range replaced.
#include <gtest/gtest.h>

#include <regex>

#include "swarm/isolation/cyclone_config.hpp"

using namespace swarm::isolation;

namespace {
std::string shipped() { return read_text_file(std::string(SWARM_SOURCE_DIR) + "/deploy/cyclonedds.xml"); }
int count(const std::string& s, const std::string& what) {
  int n = 0;
  for (auto p = s.find(what); p != std::string::npos; p = s.find(what, p + 1)) ++n;
  return n;
}
}  // namespace

TEST(CycloneConfig, BindsToTheGivenInterfaceAndListsEveryPeerWithoutMulticast) {
  CycloneSettings s;
  s.interface = "eth0";
  s.peers = {"10.77.5.1", "10.77.5.2", "10.77.5.3"};
  const std::string x = cyclone_config(shipped(), s);
  EXPECT_NE(x.find("<NetworkInterface name=\"eth0\" />"), std::string::npos) << x;
  EXPECT_EQ(x.find("name=\"lo\""), std::string::npos) << "the loopback binding is replaced";
  EXPECT_EQ(x.find("127.0.0.1"), std::string::npos) << "the loopback peer is replaced";
  for (const auto& p : s.peers) EXPECT_EQ(count(x, "<Peer address=\"" + p + "\" />"), 1) << p;
  EXPECT_EQ(count(x, "<Peer "), 3);
  EXPECT_NE(x.find("<AllowMulticast>false</AllowMulticast>"), std::string::npos);
  EXPECT_NE(x.find("<MaxAutoParticipantIndex>3</MaxAutoParticipantIndex>"), std::string::npos);
}

TEST(CycloneConfig, KeepsEveryOtherSettingOfTheShippedFile) {
  const std::string base = shipped();
  const std::string x = cyclone_config(base, CycloneSettings{"eth0", {"a"}, 3});
  for (const char* keep :
       {"<DontRoute>true</DontRoute>", "<ParticipantIndex>auto</ParticipantIndex>", "<DomainGain>1000</DomainGain>",
        "<LeaseDuration>5s</LeaseDuration>", "<Domain Id=\"any\">"}) {
    ASSERT_NE(base.find(keep), std::string::npos) << "the shipped file changed: " << keep;
    EXPECT_NE(x.find(keep), std::string::npos) << keep;
  }
}

TEST(CycloneConfig, RefusesABaseWithoutTheElementsToReplaceAndUnsafeNames) {
  EXPECT_THROW(cyclone_config("<CycloneDDS><Domain/></CycloneDDS>", {}), std::runtime_error);
  EXPECT_THROW(cyclone_config(shipped(), CycloneSettings{"eth0\" evil=\"", {}, 3}), std::invalid_argument);
  EXPECT_THROW(cyclone_config(shipped(), CycloneSettings{"eth0", {"a\"/><x"}, 3}), std::invalid_argument);
}

TEST(CycloneConfig, MulticastDiscoveryMarksTheInterfaceAndKeepsTheDataUnicast) {
  CycloneSettings s;
  s.interface = "eth0";
  s.multicast_discovery = true;
  const std::string x = cyclone_config(shipped(), s);
  EXPECT_NE(x.find("<NetworkInterface name=\"eth0\" multicast=\"true\" />"), std::string::npos) << x;
  EXPECT_NE(x.find("<AllowMulticast>spdp</AllowMulticast>"), std::string::npos) << "discovery only, not data";
  EXPECT_EQ(count(x, "<Peer "), 0);
  EXPECT_EQ(x.find("127.0.0.1"), std::string::npos);
  s.peers = {"agent-1"};
  EXPECT_THROW(cyclone_config(shipped(), s), std::invalid_argument)
      << "peers and multicast discovery exclude each other";
}
