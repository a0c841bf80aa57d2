#pragma once
// Secure mode (DDS Security 1.1, Cyclone's built-in plugins): a run's certificate authority, one
// identity per process, the governance document and a permissions document per process, all
// generated with OpenSSL's libcrypto into RUN/security/ (dir 0700, files 0600), and the Cyclone
// configuration fragment (<Security>...</Security>) that makes a process use its identity.
// Who may write what, and why: docs/SECURITY.md, "Secure mode".
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace swarm::security {

// Anything that stops the credentials from being made: an unwritable folder, an OpenSSL
// failure (its error text is included), a name that is not a swarm process.
class SecurityError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// What a process is to the access rules.
enum class Role { field_service, agent, recorder, launcher };

struct ProcessIdentity {
  std::string name;  // "agent-3", "field_service", "recorder", "launcher"
  Role role = Role::agent;
  unsigned agent = 0;  // Role::agent only
};
// "agent-3" -> {agent, 3}; "field_service", "recorder", "launcher". Throws SecurityError otherwise.
ProcessIdentity identity_of(const std::string& process_name);

// The protection of user data on the wire (governance data_protection_kind), measured in
// docs/SECURITY.md: encrypt (AES-GCM) is the default.
enum class DataProtection { none, sign, encrypt };

// The OMG DDS Security 1.1 documents, unsigned (the XML itself).
// Governance: unauthenticated participants refused, join access control on, discovery and
// liveliness encrypted, every topic read- and write-access-controlled with `data` protection.
std::string governance_xml(int domain, DataProtection data);
// Permissions of one process in `domain` (docs/SECURITY.md has the table):
// * agent N publishes its per-agent and group topics in partition "agent.N" only, reads its own
//   readings (partition "agent.N") and every other topic except other agents' readings;
// * the field service publishes the clock, readings (partitions "agent.*"), events, reports and
//   targets; the launcher publishes events and reports (fault injection) in "launcher"; the
//   recorder publishes nothing. Every process reads the rest.
// `not_before` / `not_after`: ISO 8601 UTC ("2026-12-18T11:00:00").
std::string permissions_xml(const ProcessIdentity& who, const std::string& subject, int domain,
                            const std::string& not_before, const std::string& not_after);
// The certificate subject of a process, as it appears in its permissions ("CN=agent-3,O=swarm run").
std::string subject_of(const std::string& process_name);

// Where one process's files are.
struct ProcessFiles {
  std::filesystem::path certificate, private_key, permissions;
};

// A run's credentials in `dir` (RUN/security).
class RunCredentials {
 public:
  // Creates `dir` (0700; it must not hold credentials already), the CA (key + self-signed
  // certificate), the signed governance document and, for each of `processes`, a key, a
  // certificate signed by the CA and a signed permissions document, every file 0600. Throws
  // SecurityError naming the file or the OpenSSL call that failed (after removing what it wrote).
  static RunCredentials create(const std::filesystem::path& dir, int domain, const std::vector<std::string>& processes,
                               DataProtection data = DataProtection::encrypt);
  // The credentials already in `dir` (e.g. for a process started by hand).
  static RunCredentials open(const std::filesystem::path& dir);

  const std::filesystem::path& dir() const { return dir_; }
  std::filesystem::path ca_certificate() const;
  std::filesystem::path governance() const;
  ProcessFiles files_of(const std::string& process_name) const;
  bool has(const std::string& process_name) const;
  // The Cyclone configuration fragment for one process (to append to CYCLONEDDS_URI after a
  // comma): <Security> with the plugins' absolute paths (plugin_library) and this process's files.
  std::string config_fragment(const std::string& process_name) const;
  // The same fragment in a Cyclone configuration file of its own (NAME.xml, 0600, written by
  // create), for CYCLONEDDS_URI="file://deploy/cyclonedds.xml,file://RUN/security/NAME.xml".
  std::filesystem::path config_file(const std::string& process_name) const;

 private:
  explicit RunCredentials(std::filesystem::path dir) : dir_(std::move(dir)) {}
  std::filesystem::path dir_;
};

// The absolute path of a Cyclone security plugin ("dds_security_auth", "dds_security_ac",
// "dds_security_crypto"): found beside the libddsc this process uses, or in its private folder
// (Debian: libddsc0debian/). Cyclone would otherwise dlopen the bare name, which the dynamic
// loader does not find in Debian's private folder. Throws SecurityError when it is not there.
std::string plugin_library(const std::string& name);

}  // namespace swarm::security
