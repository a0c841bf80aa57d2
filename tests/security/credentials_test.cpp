// swarm_security: the run CA, identities and signed documents secure mode gives every process.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "swarm/security/credentials.hpp"

using namespace swarm::security;
namespace fs = std::filesystem;

namespace {

fs::path fresh(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("swarm-security-" + name + "-" + std::to_string(::getpid()));
  fs::remove_all(d);
  return d;
}

unsigned mode_of(const fs::path& p) {
  struct stat st {};
  EXPECT_EQ(::stat(p.c_str(), &st), 0) << p;
  return st.st_mode & 07777;
}

std::string text_of(const fs::path& p) {
  std::ifstream f(p);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

}  // namespace

TEST(Credentials, EveryKeyAndDocumentIsReadableByItsOwnerOnlyAndTheFolderIsPrivate) {
  const fs::path dir = fresh("modes") / "security";
  const RunCredentials rc =
      RunCredentials::create(dir, 7, {"field_service", "recorder", "launcher", "agent-0", "agent-1"});
  EXPECT_EQ(mode_of(dir), 0700u);
  std::size_t files = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    EXPECT_EQ(mode_of(e.path()), 0600u) << e.path();
    ++files;
  }
  EXPECT_EQ(files, 3u + 5u * 4u);  // CA key, CA certificate, governance; key, certificate, permissions, config each
  for (const std::string name : {"field_service", "agent-1"}) {
    EXPECT_TRUE(rc.has(name));
    EXPECT_NE(text_of(rc.files_of(name).private_key).find("BEGIN PRIVATE KEY"), std::string::npos);
    EXPECT_NE(text_of(rc.files_of(name).certificate).find("BEGIN CERTIFICATE"), std::string::npos);
  }
  EXPECT_FALSE(rc.has("agent-2"));
  fs::remove_all(dir.parent_path());
}

TEST(Credentials, DocumentsAreSignedSmimeWithTheDocumentAsText) {
  const fs::path dir = fresh("smime");
  const RunCredentials rc = RunCredentials::create(dir, 3, {"agent-0"});
  const std::string gov = text_of(rc.governance());
  EXPECT_NE(gov.find("multipart/signed"), std::string::npos);
  EXPECT_NE(gov.find("Content-Type: text/plain"), std::string::npos);
  EXPECT_NE(gov.find("<allow_unauthenticated_participants>false</allow_unauthenticated_participants>"),
            std::string::npos);
  const std::string perm = text_of(rc.files_of("agent-0").permissions);
  EXPECT_NE(perm.find("<subject_name>CN=agent-0,O=swarm</subject_name>"), std::string::npos);
  // `openssl smime -verify` (the tool the OMG and Cyclone examples sign with) accepts them.
  if (std::system("command -v openssl > /dev/null 2>&1") == 0) {
    for (const fs::path& doc : {rc.governance(), rc.files_of("agent-0").permissions}) {
      const std::string cmd = "openssl smime -verify -text -in '" + doc.string() + "' -CAfile '" +
                              rc.ca_certificate().string() + "' -out /dev/null 2> /dev/null";
      EXPECT_EQ(std::system(cmd.c_str()), 0) << doc;
    }
  }
  fs::remove_all(dir);
}

TEST(Credentials, AnAgentMayPublishOnlyInItsOwnPartitionAndReadOnlyItsOwnReadings) {
  const std::string xml =
      permissions_xml(identity_of("agent-4"), subject_of("agent-4"), 9, "2026-01-01T00:00:00", "2026-02-01T00:00:00");
  const auto publish = xml.find("<publish>");
  ASSERT_NE(publish, std::string::npos);
  EXPECT_NE(xml.find("<partition>agent.4</partition>", publish), std::string::npos);
  EXPECT_EQ(xml.find("swarm/clock"), std::string::npos);
  // Its readings in its partition; a reading reader anywhere else is denied before "read the rest".
  const auto deny = xml.find("<deny_rule>");
  ASSERT_NE(deny, std::string::npos);
  EXPECT_LT(xml.find("<topic>swarm/reading</topic>"), deny);
  EXPECT_LT(deny, xml.rfind("<topic>*</topic>"));
  EXPECT_NE(xml.find("<default>DENY</default>"), std::string::npos);
  EXPECT_NE(xml.find("<domains><id>9</id></domains>"), std::string::npos);
}

TEST(Credentials, OnlyTheFieldServicePublishesTheClockAndReadingsAndTheRecorderPublishesNothing) {
  const auto perms = [](const std::string& who) {
    return permissions_xml(identity_of(who), subject_of(who), 1, "2026-01-01T00:00:00", "2026-02-01T00:00:00");
  };
  const std::string field = perms("field_service");
  EXPECT_NE(field.find("<topic>swarm/clock</topic>"), std::string::npos);
  EXPECT_NE(field.find("<partition>agent.*</partition>"), std::string::npos);
  EXPECT_EQ(field.find("swarm/pose"), std::string::npos);
  EXPECT_EQ(perms("recorder").find("<publish>"), std::string::npos);
  const std::string launcher = perms("launcher");
  EXPECT_EQ(launcher.find("swarm/clock"), std::string::npos);
  EXPECT_EQ(launcher.find("swarm/pose"), std::string::npos);
}

TEST(Credentials, ANameThatIsNoSwarmProcessIsRefused) {
  EXPECT_THROW(identity_of("agent-"), SecurityError);
  EXPECT_THROW(identity_of("agent-x"), SecurityError);
  EXPECT_THROW(identity_of("rogue"), SecurityError);
  EXPECT_EQ(identity_of("agent-12").agent, 12u);
}

TEST(Credentials, AFolderThatCannotBeWrittenIsAClearErrorAndLeavesNothing) {
  const fs::path base = fresh("unwritable");
  fs::create_directories(base);
  std::ofstream(base / "security") << "a file where the folder should be\n";
  try {
    (void)RunCredentials::create(base / "security", 1, {"agent-0"});
    FAIL() << "expected a SecurityError";
  } catch (const SecurityError& e) {
    EXPECT_NE(std::string(e.what()).find((base / "security").string()), std::string::npos) << e.what();
  }
  EXPECT_TRUE(fs::is_regular_file(base / "security"));  // left as it was
  fs::remove_all(base);
}

TEST(Credentials, AFolderThatAlreadyHoldsCredentialsIsNotOverwritten) {
  const fs::path dir = fresh("twice");
  (void)RunCredentials::create(dir, 1, {"agent-0"});
  const std::string ca = text_of(dir / "ca.cert.pem");
  EXPECT_THROW((void)RunCredentials::create(dir, 1, {"agent-0"}), SecurityError);
  EXPECT_EQ(text_of(dir / "ca.cert.pem"), ca);
  fs::remove_all(dir);
}

TEST(Credentials, TheConfigFragmentNamesThePluginsByAbsolutePath) {
  const fs::path dir = fresh("fragment");
  const RunCredentials rc = RunCredentials::create(dir, 1, {"agent-0"});
  const std::string f = rc.config_fragment("agent-0");
  for (const char* plugin : {"dds_security_auth", "dds_security_ac", "dds_security_crypto"}) {
    const std::string path = plugin_library(plugin);
    EXPECT_TRUE(fs::path(path).is_absolute()) << path;
    EXPECT_TRUE(fs::exists(path)) << path;
    EXPECT_NE(f.find("<Library path=\"" + path + "\""), std::string::npos);
  }
  EXPECT_NE(f.find("file:" + rc.files_of("agent-0").private_key.string()), std::string::npos);
  EXPECT_NE(text_of(rc.config_file("agent-0")).find(f), std::string::npos);
  fs::remove_all(dir);
}
