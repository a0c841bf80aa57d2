// Network namespaces for real (root): setup and teardown leave the host untouched, partitions and
// drops inside namespaces act on real packets, and a dead owner's namespaces are found and removed.
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>
#include <thread>

#include "swarm/isolation/command.hpp"
#include "swarm/isolation/netns.hpp"

using namespace swarm::isolation;
using namespace std::chrono_literals;

namespace {

// What the host's own network looks like: interface names, named namespaces, the nft ruleset.
struct HostSnapshot {
  std::set<std::string> links;
  std::string ruleset;
  static HostSnapshot take() {
    HostSnapshot s;
    const CommandResult l = run_command("ip", {"-o", "link", "show"});
    std::istringstream in(l.output);
    for (std::string line; std::getline(in, line);) {
      const auto a = line.find(": "), b = line.find(':', a + 2);
      if (a != std::string::npos && b != std::string::npos) s.links.insert(line.substr(a + 2, b - a - 2));
    }
    s.ruleset = run_command("nft", {"list", "ruleset"}).output;
    return s;
  }
};

std::vector<std::string> netns_with_prefix(const std::string& prefix) {
  std::vector<std::string> out;
  std::istringstream in(run_command("ip", {"netns", "list"}).output);
  for (std::string line; std::getline(in, line);)
    if (line.rfind(prefix + "-", 0) == 0) out.push_back(line.substr(0, line.find(' ')));
  return out;
}

std::string skip_reason() { return unavailable_reason(); }

// A UDP socket created inside a member's namespace and bound to its address.
struct UdpEnd {
  int fd = -1;
  sockaddr_in addr{};
  UdpEnd(const Network& net, const std::string& member, int port) {
    NetnsGuard in(net.netns_path(member));
    fd = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    addr.sin_family = AF_INET;
    addr.sin_port = htons(static_cast<uint16_t>(port));
    ::inet_pton(AF_INET, net.member(member).address.c_str(), &addr.sin_addr);
    EXPECT_EQ(::bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr), 0) << std::strerror(errno);
    timeval tv{0, 100000};
    ::setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
  }
  ~UdpEnd() {
    if (fd >= 0) ::close(fd);
  }
  // Sends `n` datagrams to `to` and returns how many `to` received.
  int send_to(UdpEnd& to, int n) {
    char b[16] = "ping";
    for (int i = 0; i < n; ++i)
      (void)::sendto(fd, b, sizeof b, 0, reinterpret_cast<sockaddr*>(&to.addr), sizeof to.addr);
    int got = 0;
    while (::recv(to.fd, b, sizeof b, 0) > 0) ++got;
    return got;
  }
};

}  // namespace

class Netns : public ::testing::Test {
 protected:
  void SetUp() override {
    if (const std::string why = skip_reason(); !why.empty()) GTEST_SKIP() << why;
  }
};

TEST_F(Netns, SetsUpAndTearsDownNamespacesAndLeavesTheHostUntouched) {
  for (const int n : {3, 16}) {
    const HostSnapshot before = HostSnapshot::take();
    std::vector<std::string> names;
    for (int i = 0; i < n; ++i) names.push_back("agent-" + std::to_string(i));
    auto net = Network::create(names, NetworkOptions{"", 200, "", ""});
    const std::string prefix = net->prefix();
    EXPECT_EQ(netns_with_prefix(prefix).size(), static_cast<std::size_t>(n + 1)) << "the members and the switch";
    EXPECT_TRUE(std::filesystem::exists(net->state_file()));
    const HostSnapshot during = HostSnapshot::take();
    EXPECT_EQ(during.links, before.links) << "no interface in the host's namespace";
    EXPECT_EQ(during.ruleset, before.ruleset);
    // Each member: lo and eth0 up, its address on eth0.
    const CommandResult a =
        run_command("ip", {"-n", net->member("agent-1").netns, "-o", "addr", "show", "dev", "eth0"});
    EXPECT_NE(a.output.find(net->member("agent-1").address + "/24"), std::string::npos) << a.output;
    const CommandResult lo = run_command("ip", {"-n", net->member("agent-1").netns, "-o", "link", "show", "dev", "lo"});
    EXPECT_NE(lo.output.find("UP"), std::string::npos) << lo.output;
    const std::vector<std::string> left = net->teardown();
    EXPECT_TRUE(left.empty());
    std::printf("[ measure ] %d namespaces (+ switch): setup %.3f s, teardown %.3f s (shared 2-core machine)\n", n,
                net->setup_seconds(), net->teardown_seconds());
    RecordProperty("setup_s_" + std::to_string(n), std::to_string(net->setup_seconds()));
    RecordProperty("teardown_s_" + std::to_string(n), std::to_string(net->teardown_seconds()));
    EXPECT_TRUE(netns_with_prefix(prefix).empty());
    EXPECT_FALSE(std::filesystem::exists(net->state_file()));
    const HostSnapshot after = HostSnapshot::take();
    EXPECT_EQ(after.links, before.links);
    EXPECT_EQ(after.ruleset, before.ruleset);
  }
}

TEST_F(Netns, APartitionBlocksUdpBetweenTwoNamespacesAndHealRestoresIt) {
  auto net = Network::create({"a", "b", "c"}, NetworkOptions{"", 201, "", ""});
  UdpEnd a(*net, "a", 9100), b(*net, "b", 9100), c(*net, "c", 9100);
  ASSERT_EQ(a.send_to(b, 5), 5) << "the bridge carries a's packets to b";
  ASSERT_EQ(b.send_to(a, 5), 5);
  net->partition({"a"}, {"b"});
  EXPECT_EQ(a.send_to(b, 5), 0) << "partitioned: a -> b blocked";
  EXPECT_EQ(b.send_to(a, 5), 0) << "partitioned: b -> a blocked";
  EXPECT_EQ(a.send_to(c, 5), 5) << "c is not part of the partition";
  EXPECT_EQ(c.send_to(b, 5), 5);
  EXPECT_GE(net->dropped_packets("a") + net->dropped_packets("b"), 10u);
  net->heal();
  EXPECT_EQ(a.send_to(b, 5), 5) << "healed";
  EXPECT_EQ(b.send_to(a, 5), 5);
  EXPECT_TRUE(net->teardown().empty());
}

TEST_F(Netns, ADropRuleDropsThatFractionOfOutgoingPacketsUntilRemoved) {
  auto net = Network::create({"a", "b"}, NetworkOptions{"", 202, "", ""});
  UdpEnd a(*net, "a", 9200), b(*net, "b", 9200);
  const int all = net->drop("a", 1.0, {"b"});
  EXPECT_EQ(a.send_to(b, 20), 0);
  net->remove_drop("a", all);
  EXPECT_EQ(a.send_to(b, 20), 20);
  const int half = net->drop("a", 0.5);
  int got = 0;
  for (int i = 0; i < 8; ++i) got += a.send_to(b, 50);  // 400 packets (small bursts: the socket buffer)
  EXPECT_GT(got, 120) << "about half of 400 arrive";
  EXPECT_LT(got, 280);
  net->remove_drop("a", half);
  EXPECT_EQ(a.send_to(b, 20), 20);
  EXPECT_THROW(net->drop("a", 1.5), std::invalid_argument);
  EXPECT_TRUE(net->teardown().empty());
}

TEST_F(Netns, TheNamespacesOfADeadOwnerAreRemovedAndALiveOwnersAreKept) {
  // A child creates a network and is killed before it can tear it down (as a launcher on SIGKILL).
  char file[] = "/tmp/swarm-netns-owner-XXXXXX";
  const int fd = ::mkstemp(file);
  ASSERT_GE(fd, 0);
  ::close(fd);
  const pid_t pid = ::fork();
  if (pid == 0) {
    try {
      auto net = Network::create({"agent-0", "agent-1"}, NetworkOptions{"", 203, "", ""});
      std::ofstream(file) << net->prefix() << "\n";
      for (;;) ::pause();
    } catch (...) {
      ::_exit(1);
    }
  }
  std::string prefix;
  for (int i = 0; i < 500 && prefix.empty(); ++i) {
    std::this_thread::sleep_for(10ms);
    std::ifstream(file) >> prefix;
  }
  ASSERT_FALSE(prefix.empty());
  ::kill(pid, SIGKILL);
  ::waitpid(pid, nullptr, 0);
  std::filesystem::remove(file);
  ASSERT_EQ(netns_with_prefix(prefix).size(), 3u) << "the dead owner's namespaces are still there";

  auto mine = Network::create({"agent-0"}, NetworkOptions{"", 204, "", ""});  // a live owner
  bool listed_dead = false, listed_live = false;
  for (const auto& r : list_runs()) {
    if (r.prefix == prefix) listed_dead = !r.owner_alive;
    if (r.prefix == mine->prefix()) listed_live = r.owner_alive;
  }
  EXPECT_TRUE(listed_dead);
  EXPECT_TRUE(listed_live);
  const CleanResult c = clean_leftovers();
  EXPECT_TRUE(c.errors.empty());
  EXPECT_TRUE(netns_with_prefix(prefix).empty()) << "the leftovers are gone";
  EXPECT_EQ(netns_with_prefix(mine->prefix()).size(), 2u) << "a live owner's namespaces are kept";
  EXPECT_NE(std::find(c.kept.begin(), c.kept.end(), mine->prefix()), c.kept.end());
  EXPECT_TRUE(mine->teardown().empty());
}

TEST_F(Netns, NamespacesOfOursWithoutAStateFileAreRemovedAsOrphans) {
  const std::string orphan = "swarm-abc123-agent-0";
  ASSERT_TRUE(run_command("ip", {"netns", "add", orphan}).ok());
  const std::string other = "someone-elses-ns";
  ASSERT_TRUE(run_command("ip", {"netns", "add", other}).ok());
  const CleanResult c = clean_leftovers();
  EXPECT_NE(std::find(c.removed_namespaces.begin(), c.removed_namespaces.end(), orphan), c.removed_namespaces.end());
  EXPECT_FALSE(std::filesystem::exists("/run/netns/" + orphan));
  EXPECT_TRUE(std::filesystem::exists("/run/netns/" + other)) << "a namespace that is not ours is never touched";
  (void)run_command("ip", {"netns", "delete", other});
}

TEST_F(Netns, RefusesBadMemberNames) {
  EXPECT_THROW(Network::create({"Agent 0"}), std::invalid_argument);
  EXPECT_THROW(Network::create({"a", "a"}), std::invalid_argument);
  EXPECT_THROW(Network::create({"switch"}), std::invalid_argument);
}
