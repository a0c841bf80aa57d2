#include "swarm/security/credentials.hpp"

#include <dds/dds.h>
#include <dlfcn.h>
#include <fcntl.h>
#include <openssl/bn.h>
#include <openssl/err.h>
#include <openssl/evp.h>
#include <openssl/pem.h>
#include <openssl/pkcs7.h>
#include <openssl/x509.h>
#include <openssl/x509v3.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <ctime>
#include <memory>

namespace swarm::security {
namespace fs = std::filesystem;

namespace {

// ---- OpenSSL ownership and errors ----------------------------------------------------------------
struct Free {
  void operator()(EVP_PKEY* p) const { EVP_PKEY_free(p); }
  void operator()(X509* p) const { X509_free(p); }
  void operator()(BIO* p) const { BIO_free(p); }
  void operator()(PKCS7* p) const { PKCS7_free(p); }
  void operator()(BIGNUM* p) const { BN_free(p); }
  void operator()(X509_EXTENSION* p) const { X509_EXTENSION_free(p); }
};
using Key = std::unique_ptr<EVP_PKEY, Free>;
using Cert = std::unique_ptr<X509, Free>;
using Bio = std::unique_ptr<BIO, Free>;

// Throws SecurityError("OpenSSL WHAT: <the library's error queue>").
[[noreturn]] void openssl_failed(const std::string& what) {
  std::string detail;
  for (unsigned long e = ERR_get_error(); e != 0; e = ERR_get_error()) {
    char buf[256];
    ERR_error_string_n(e, buf, sizeof buf);
    detail += (detail.empty() ? "" : "; ") + std::string(buf);
  }
  throw SecurityError("OpenSSL " + what + " failed" + (detail.empty() ? "" : ": " + detail));
}
template <typename T>
T* need(T* p, const char* what) {
  if (!p) openssl_failed(what);
  return p;
}
void need(int rc, const char* what) {
  if (rc <= 0) openssl_failed(what);
}

std::string bio_text(BIO* b) {
  char* data = nullptr;
  const long n = BIO_get_mem_data(b, &data);
  return n > 0 ? std::string(data, static_cast<std::size_t>(n)) : std::string();
}

// Writes `text` to `path`, created 0600 (never readable by others, whatever the umask); refuses
// to replace an existing file. The file appears whole or not at all: it is written and synced
// under a temporary name, then linked to `path` (a process that starts once `path` exists, as a
// test's rogue does, read an empty config before: "create domain: Error").
void write_private(const fs::path& path, const std::string& text) {
  if (fs::exists(path)) throw SecurityError("cannot create " + path.string() + ": it exists");
  const fs::path tmp = path.string() + ".writing";
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0600);
  if (fd < 0) throw SecurityError("cannot create " + tmp.string() + ": " + std::strerror(errno));
  bool ok = ::fchmod(fd, 0600) == 0;
  for (std::size_t off = 0; ok && off < text.size();) {
    const ssize_t n = ::write(fd, text.data() + off, text.size() - off);
    if (n < 0 && errno == EINTR) continue;
    ok = n > 0;
    off += ok ? static_cast<std::size_t>(n) : 0;
  }
  int err = ok ? 0 : errno;
  if (ok && ::fsync(fd) != 0) ok = false, err = errno;
  ::close(fd);
  if (ok && ::link(tmp.c_str(), path.c_str()) != 0) ok = false, err = errno;  // (EEXIST: never replaced)
  ::unlink(tmp.c_str());
  if (!ok) throw SecurityError("cannot write " + path.string() + ": " + std::strerror(err));
}

Key new_key() {
  // ECDSA P-256: the curve Cyclone's PKI-DH plugin takes besides RSA-2048, and much faster to
  // make and to use in the handshake.
  return Key(need(EVP_EC_gen("P-256"), "EC P-256 key generation"));
}

void add_extension(X509* cert, X509* issuer, int nid, const char* value) {
  X509V3_CTX ctx;
  X509V3_set_ctx(&ctx, issuer, cert, nullptr, nullptr, 0);
  std::unique_ptr<X509_EXTENSION, Free> ext(need(X509V3_EXT_conf_nid(nullptr, &ctx, nid, value), "X509 extension"));
  need(X509_add_ext(cert, ext.get(), -1), "X509_add_ext");
}

constexpr long kValidDays = 30;

// A certificate for `key` with subject O=swarm, CN=`cn`, signed by (issuer, issuer_key), or
// self-signed (a CA) when issuer is null.
Cert new_certificate(EVP_PKEY* key, const std::string& cn, X509* issuer, EVP_PKEY* issuer_key) {
  Cert cert(need(X509_new(), "X509_new"));
  X509* c = cert.get();
  need(X509_set_version(c, 2), "X509_set_version");
  std::unique_ptr<BIGNUM, Free> serial(need(BN_new(), "BN_new"));
  need(BN_rand(serial.get(), 63, BN_RAND_TOP_ANY, BN_RAND_BOTTOM_ANY), "BN_rand");
  need(BN_to_ASN1_INTEGER(serial.get(), X509_get_serialNumber(c)), "BN_to_ASN1_INTEGER");
  need(X509_gmtime_adj(X509_getm_notBefore(c), -3600) != nullptr, "X509_gmtime_adj");
  need(X509_gmtime_adj(X509_getm_notAfter(c), kValidDays * 86400) != nullptr, "X509_gmtime_adj");
  need(X509_set_pubkey(c, key), "X509_set_pubkey");
  X509_NAME* name = X509_get_subject_name(c);
  need(X509_NAME_add_entry_by_txt(name, "O", MBSTRING_ASC, reinterpret_cast<const unsigned char*>("swarm"), -1, -1, 0),
       "X509_NAME_add_entry_by_txt");
  need(X509_NAME_add_entry_by_txt(name, "CN", MBSTRING_ASC, reinterpret_cast<const unsigned char*>(cn.c_str()), -1, -1,
                                  0),
       "X509_NAME_add_entry_by_txt");
  const bool ca = issuer == nullptr;
  need(X509_set_issuer_name(c, ca ? name : X509_get_subject_name(issuer)), "X509_set_issuer_name");
  add_extension(c, ca ? c : issuer, NID_basic_constraints, ca ? "critical,CA:TRUE" : "critical,CA:FALSE");
  add_extension(c, ca ? c : issuer, NID_key_usage,
                ca ? "critical,keyCertSign,cRLSign,digitalSignature" : "critical,digitalSignature,keyAgreement");
  need(X509_sign(c, ca ? key : issuer_key, EVP_sha256()), "X509_sign");
  return cert;
}

std::string pem_of(X509* cert) {
  Bio b(need(BIO_new(BIO_s_mem()), "BIO_new"));
  need(PEM_write_bio_X509(b.get(), cert), "PEM_write_bio_X509");
  return bio_text(b.get());
}
std::string pem_of(EVP_PKEY* key) {
  Bio b(need(BIO_new(BIO_s_mem()), "BIO_new"));
  need(PEM_write_bio_PrivateKey(b.get(), key, nullptr, nullptr, 0, nullptr, nullptr), "PEM_write_bio_PrivateKey");
  return bio_text(b.get());
}

// S/MIME, detached, text: what `openssl smime -sign -text -signer ca.pem -inkey ca.key` writes
// and what Cyclone's access-control plugin verifies against the permissions CA.
std::string smime_sign(const std::string& document, X509* ca, EVP_PKEY* ca_key) {
  const int flags = PKCS7_DETACHED | PKCS7_TEXT | PKCS7_STREAM;
  Bio in(need(BIO_new_mem_buf(document.data(), static_cast<int>(document.size())), "BIO_new_mem_buf"));
  std::unique_ptr<PKCS7, Free> p7(need(PKCS7_sign(ca, ca_key, nullptr, in.get(), flags), "PKCS7_sign"));
  Bio out(need(BIO_new(BIO_s_mem()), "BIO_new"));
  need(SMIME_write_PKCS7(out.get(), p7.get(), in.get(), flags), "SMIME_write_PKCS7");
  return bio_text(out.get());
}

std::string iso_utc(std::time_t t) {
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%S", &tm);
  return buf;
}

const char* protection_name(DataProtection p) {
  switch (p) {
    case DataProtection::none: return "NONE";
    case DataProtection::sign: return "SIGN";
    case DataProtection::encrypt: return "ENCRYPT";
  }
  return "ENCRYPT";
}

// A path that goes into Cyclone's XML and into the comma-separated CYCLONEDDS_URI as is.
void check_config_path(const fs::path& p) {
  for (const char c : p.string())
    if (c == ',' || c == '<' || c == '>' || c == '&' || c == '"' || c == '\'')
      throw SecurityError(
          "secure mode: the run folder's path " + p.string() +
          " holds a character (,<>&\"') that cannot go into a Cyclone DDS configuration; choose another --out");
}

// The topics each role publishes (docs/SECURITY.md, "Secure mode").
constexpr const char* kAgentTopics[] = {"swarm/pose",        "swarm/presence",       "swarm/measurement",
                                        "swarm/event",       "swarm/report",         "swarm/group/msg",
                                        "swarm/group/state", "swarm/group/estimate", "swarm/switch"};
constexpr const char* kFieldTopics[] = {"swarm/clock", "swarm/event", "swarm/report", "swarm/target"};
constexpr const char* kLauncherTopics[] = {"swarm/event", "swarm/report"};

std::string topics_xml(const char* const* begin, const char* const* end, const char* indent) {
  std::string s = std::string(indent) + "<topics>";
  for (auto it = begin; it != end; ++it) s += "<topic>" + std::string(*it) + "</topic>";
  return s + "</topics>\n";
}
std::string partitions_xml(const std::string& p, const char* indent) {
  return std::string(indent) + "<partitions><partition>" + p + "</partition></partitions>\n";
}

}  // namespace

ProcessIdentity identity_of(const std::string& name) {
  if (name == "field_service") return {name, Role::field_service, 0};
  if (name == "recorder") return {name, Role::recorder, 0};
  if (name == "launcher") return {name, Role::launcher, 0};
  if (name.rfind("agent-", 0) == 0 && name.size() > 6 && name.size() <= 16 &&
      name.find_first_not_of("0123456789", 6) == std::string::npos)
    return {name, Role::agent, static_cast<unsigned>(std::stoul(name.substr(6)))};
  throw SecurityError("secure mode: '" + name +
                      "' is not a swarm process (field_service, recorder, launcher, agent-N)");
}

std::string subject_of(const std::string& process_name) { return "CN=" + process_name + ",O=swarm"; }

std::string governance_xml(int domain, DataProtection data) {
  const std::string d = std::to_string(domain);
  const std::string p = protection_name(data);
  return "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
         "<dds xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\"\n"
         "     xsi:noNamespaceSchemaLocation=\"http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd\">\n"
         "  <domain_access_rules>\n"
         "    <domain_rule>\n"
         "      <domains><id>" +
         d +
         "</id></domains>\n"
         "      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>\n"
         "      <enable_join_access_control>true</enable_join_access_control>\n"
         "      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>\n"
         "      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>\n"
         "      <rtps_protection_kind>NONE</rtps_protection_kind>\n"
         "      <topic_access_rules>\n"
         "        <topic_rule>\n"
         "          <topic_expression>*</topic_expression>\n"
         "          <enable_discovery_protection>true</enable_discovery_protection>\n"
         "          <enable_liveliness_protection>true</enable_liveliness_protection>\n"
         "          <enable_read_access_control>true</enable_read_access_control>\n"
         "          <enable_write_access_control>true</enable_write_access_control>\n"
         "          <metadata_protection_kind>NONE</metadata_protection_kind>\n"
         "          <data_protection_kind>" +
         p +
         "</data_protection_kind>\n"
         "        </topic_rule>\n"
         "      </topic_access_rules>\n"
         "    </domain_rule>\n"
         "  </domain_access_rules>\n"
         "</dds>\n";
}

std::string permissions_xml(const ProcessIdentity& who, const std::string& subject, int domain,
                            const std::string& not_before, const std::string& not_after) {
  const std::string d = "          <domains><id>" + std::to_string(domain) + "</id></domains>\n";
  const char* in = "          ";
  const auto rule = [&](const char* kind, const std::string& criteria) {
    return std::string("        <") + kind + ">\n" + d + criteria + "        </" + kind + ">\n";
  };
  const auto criterion = [&](const char* ps, const std::string& topics, const std::string& partition) {
    return std::string(in) + "<" + ps + ">\n" + "  " + topics + "  " + partitions_xml(partition, in) + in + "</" + ps +
           ">\n";
  };
  const auto list = [&](const char* const* b, const char* const* e) { return topics_xml(b, e, in); };
  const std::string every_topic = std::string(in) + "<topics><topic>*</topic></topics>\n";
  const std::string reading = std::string(in) + "<topics><topic>swarm/reading</topic></topics>\n";
  std::string rules;
  switch (who.role) {
    case Role::agent: {
      const std::string own = "agent." + std::to_string(who.agent);
      // Its own topics in its own partition, its own readings; never another agent's readings;
      // every other topic read in any partition. Rules apply in order: the first that matches decides.
      rules += rule("allow_rule", criterion("publish", list(std::begin(kAgentTopics), std::end(kAgentTopics)), own) +
                                      criterion("subscribe", reading, own));
      rules += rule("deny_rule", criterion("subscribe", reading, "*"));
      rules += rule("allow_rule", criterion("subscribe", every_topic, "*"));
      break;
    }
    case Role::field_service:
      rules += rule("allow_rule",
                    criterion("publish", list(std::begin(kFieldTopics), std::end(kFieldTopics)), "field_service") +
                        criterion("publish", reading, "agent.*") + criterion("subscribe", every_topic, "*"));
      break;
    case Role::launcher:
      rules += rule("allow_rule",
                    criterion("publish", list(std::begin(kLauncherTopics), std::end(kLauncherTopics)), "launcher") +
                        criterion("subscribe", every_topic, "*"));
      break;
    case Role::recorder: rules += rule("allow_rule", criterion("subscribe", every_topic, "*")); break;
  }
  return "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
         "<dds xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\"\n"
         "     xsi:noNamespaceSchemaLocation=\"http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd\">\n"
         "  <permissions>\n"
         "    <grant name=\"" +
         who.name +
         "\">\n"
         "      <subject_name>" +
         subject +
         "</subject_name>\n"
         "      <validity><not_before>" +
         not_before + "</not_before><not_after>" + not_after + "</not_after></validity>\n" + rules +
         "      <default>DENY</default>\n"
         "    </grant>\n"
         "  </permissions>\n"
         "</dds>\n";
}

RunCredentials RunCredentials::create(const fs::path& dir_in, int domain, const std::vector<std::string>& processes,
                                      DataProtection data) {
  std::error_code ec;
  const fs::path dir = fs::absolute(dir_in, ec);
  if (ec) throw SecurityError("secure mode: " + dir_in.string() + ": " + ec.message());
  check_config_path(dir);
  std::vector<ProcessIdentity> who;
  for (const auto& p : processes) who.push_back(identity_of(p));
  if (fs::exists(dir / "ca.cert.pem"))
    throw SecurityError("secure mode: " + dir.string() + " already holds a run's credentials");
  fs::create_directories(dir, ec);
  if (ec) throw SecurityError("secure mode: cannot create " + dir.string() + ": " + ec.message());
  if (::chmod(dir.c_str(), 0700) != 0)
    throw SecurityError("secure mode: cannot make " + dir.string() + " private (chmod 0700): " + std::strerror(errno));
  RunCredentials rc(dir);
  try {
    ERR_clear_error();
    const Key ca_key = new_key();
    const Cert ca = new_certificate(ca_key.get(), "swarm run CA", nullptr, nullptr);
    write_private(dir / "ca.key.pem", pem_of(ca_key.get()));
    write_private(rc.ca_certificate(), pem_of(ca.get()));
    write_private(rc.governance(), smime_sign(governance_xml(domain, data), ca.get(), ca_key.get()));
    const std::time_t now = std::time(nullptr);
    const std::string not_before = iso_utc(now - 3600), not_after = iso_utc(now + kValidDays * 86400);
    for (const auto& w : who) {
      const ProcessFiles f = rc.files_of(w.name);
      const Key key = new_key();
      const Cert cert = new_certificate(key.get(), w.name, ca.get(), ca_key.get());
      write_private(f.private_key, pem_of(key.get()));
      write_private(f.certificate, pem_of(cert.get()));
      write_private(f.permissions, smime_sign(permissions_xml(w, subject_of(w.name), domain, not_before, not_after),
                                              ca.get(), ca_key.get()));
      write_private(rc.config_file(w.name), "<CycloneDDS xmlns=\"https://cdds.io/config\"><Domain Id=\"any\">" +
                                                rc.config_fragment(w.name) + "</Domain></CycloneDDS>\n");
    }
  } catch (...) {
    fs::remove_all(dir, ec);  // nothing half-made is left for a process to pick up
    throw;
  }
  return rc;
}

RunCredentials RunCredentials::open(const fs::path& dir) {
  RunCredentials rc(fs::absolute(dir));
  if (!fs::exists(rc.ca_certificate()) || !fs::exists(rc.governance()))
    throw SecurityError("secure mode: " + dir.string() + " holds no run credentials (ca.cert.pem, governance.p7s)");
  check_config_path(rc.dir_);
  return rc;
}

fs::path RunCredentials::config_file(const std::string& name) const {
  (void)identity_of(name);
  return dir_ / (name + ".xml");
}

fs::path RunCredentials::ca_certificate() const { return dir_ / "ca.cert.pem"; }
fs::path RunCredentials::governance() const { return dir_ / "governance.p7s"; }

ProcessFiles RunCredentials::files_of(const std::string& name) const {
  (void)identity_of(name);
  return {dir_ / (name + ".cert.pem"), dir_ / (name + ".key.pem"), dir_ / (name + ".permissions.p7s")};
}

bool RunCredentials::has(const std::string& name) const {
  const ProcessFiles f = files_of(name);
  return fs::exists(f.certificate) && fs::exists(f.private_key) && fs::exists(f.permissions);
}

std::string RunCredentials::config_fragment(const std::string& name) const {
  if (!has(name)) throw SecurityError("secure mode: no credentials for " + name + " in " + dir_.string());
  const ProcessFiles f = files_of(name);
  const auto lib = [](const std::string& plugin, const std::string& init, const std::string& fini) {
    return "<Library path=\"" + plugin_library(plugin) + "\" initFunction=\"" + init + "\" finalizeFunction=\"" + fini +
           "\"/>";
  };
  return "<Security><Authentication>" + lib("dds_security_auth", "init_authentication", "finalize_authentication") +
         "<IdentityCA>file:" + ca_certificate().string() +
         "</IdentityCA><IdentityCertificate>file:" + f.certificate.string() +
         "</IdentityCertificate><PrivateKey>file:" + f.private_key.string() +
         "</PrivateKey></Authentication><AccessControl>" +
         lib("dds_security_ac", "init_access_control", "finalize_access_control") +
         "<Governance>file:" + governance().string() + "</Governance><PermissionsCA>file:" + ca_certificate().string() +
         "</PermissionsCA><Permissions>file:" + f.permissions.string() +
         "</Permissions></AccessControl><Cryptographic>" +
         lib("dds_security_crypto", "init_crypto", "finalize_crypto") + "</Cryptographic></Security>";
}

std::string plugin_library(const std::string& name) {
  const std::string file = "lib" + name + ".so";
  std::vector<fs::path> dirs;
  Dl_info info{};
  if (::dladdr(reinterpret_cast<void*>(&dds_create_participant), &info) != 0 && info.dli_fname) {
    std::error_code ec;
    const fs::path lib = fs::canonical(info.dli_fname, ec);
    if (!ec) {
      dirs.push_back(lib.parent_path());
      dirs.push_back(lib.parent_path() / "libddsc0debian");  // Debian's private folder
    }
  }
  for (const char* d : {"/usr/lib/x86_64-linux-gnu/libddsc0debian", "/usr/local/lib", "/usr/lib"}) dirs.emplace_back(d);
  for (const auto& d : dirs)
    if (fs::exists(d / file)) return (d / file).string();
  std::string looked;
  for (const auto& d : dirs) looked += (looked.empty() ? "" : ", ") + d.string();
  throw SecurityError("secure mode: the Cyclone DDS security plugin " + file + " is not installed (looked in " +
                      looked + "; Debian: apt-get install libddsc0debian)");
}

}  // namespace swarm::security
