#include "deploy/keys_command.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "deploy/cli_support.h"
#include "graph/dds_transport.h"
#include "graph/registry.h"

extern char** environ;

namespace deixis::cli {
namespace fs = std::filesystem;

namespace {

// The subject of a host's identity, as the permissions name it: attributes without spaces, since
// Cyclone's access control compares them attribute by attribute, split at ',' and '/'.
std::string CommonName(const graph::GraphSpec& spec, const std::string& who) {
  std::string cn = spec.transport.system + "-" + who;
  for (char& c : cn)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '-' && c != '_' && c != '.') c = '_';
  return cn;
}
std::string Subject(const graph::GraphSpec& spec, const std::string& who) {
  return fmt::format("CN={},O=deixis", CommonName(spec, who));
}

// Runs `args` (args[0] found on PATH), its output into `log`; the exit status, or -1.
int Spawn(const std::vector<std::string>& args, const std::string& log) {
  std::vector<char*> argv;
  std::vector<std::string> a = args;
  for (auto& s : a) argv.push_back(s.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0600);
  posix_spawn_file_actions_adddup2(&fa, 1, 2);
  pid_t pid = -1;
  const int rc = posix_spawnp(&pid, argv[0], &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  if (rc != 0) return -1;
  int status = 0;
  if (waitpid(pid, &status, 0) < 0) return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

Status Openssl(const std::vector<std::string>& args, const std::string& log) {
  std::vector<std::string> a = {"openssl"};
  a.insert(a.end(), args.begin(), args.end());
  const int rc = Spawn(a, log);
  if (rc == 0) return OkStatus();
  std::ifstream f(log);
  std::string tail, line;
  while (std::getline(f, line))
    if (!line.empty()) tail = line;
  if (rc < 0)
    return FailedPrecondition(
        "the openssl command is needed to make the keys (Debian: apt-get install openssl)");
  return Internal(fmt::format("openssl {} failed: {}", args.empty() ? "" : args[0], tail));
}

bool WriteFile(const fs::path& p, const std::string& text) {
  std::ofstream f(p);
  f << text;
  return static_cast<bool>(f);
}

}  // namespace

std::vector<std::string> Identities(const graph::GraphSpec& spec) {
  std::vector<std::string> out;
  for (const auto& p : spec.processes) out.push_back(p.name);
  return out;
}

std::string GovernanceXml(const graph::GraphSpec& spec) {
  // DDS Security 1.1, 9.4.1.2: one rule for the system's domain. Participants must authenticate
  // (no unauthenticated ones) and hold permissions to join; discovery and liveliness messages are
  // encrypted; every topic's readers and writers are checked against the permissions, and its data
  // encrypted (AES-GCM), its submessages signed.
  return fmt::format(
      R"(<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      <domains><id>{}</id></domains>
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>
      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>
      <rtps_protection_kind>NONE</rtps_protection_kind>
      <topic_access_rules>
        <topic_rule>
          <topic_expression>*</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>false</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>SIGN</metadata_protection_kind>
          <data_protection_kind>ENCRYPT</data_protection_kind>
        </topic_rule>
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
)",
      spec.transport.domain);
}

std::string PermissionsXml(const graph::GraphSpec& spec) {
  // Per process: the DDS topics (both envelopes) it writes to, or reads from, another process.
  std::map<std::string, std::set<std::string>> publish, subscribe;
  auto both = [&](std::set<std::string>* into, const std::string& topic) {
    into->insert(graph::dds::DdsTopicName(spec.transport.system, topic, false));
    into->insert(graph::dds::DdsTopicName(spec.transport.system, topic, true));
  };
  for (const auto& t : spec.topics) {
    if (t.producer < 0) continue;
    const std::string& from = spec.operators[t.producer].process;
    for (const auto& c : t.consumers) {
      const std::string& to = spec.operators[c.op].process;
      if (to == from) continue;
      both(&publish[from], t.name);
      both(&subscribe[to], t.name);
    }
  }
  std::ostringstream x;
  x << R"(<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd">
  <permissions>
)";
  for (const std::string& who : Identities(spec)) {
    x << fmt::format("    <grant name=\"{}\">\n      <subject_name>{}</subject_name>\n", who,
                     Subject(spec, who));
    x << "      "
         "<validity><not_before>2020-01-01T00:00:00</not_before><not_after>2100-01-01T00:00:00</"
         "not_after></validity>\n";
    x << fmt::format("      <allow_rule>\n        <domains><id>{}</id></domains>\n",
                     spec.transport.domain);
    for (const auto& [kind, topics] :
         {std::pair{"publish", &publish[who]}, std::pair{"subscribe", &subscribe[who]}}) {
      if (topics->empty()) continue;
      x << fmt::format("        <{}>\n          <topics>\n", kind);
      for (const auto& t : *topics) x << fmt::format("            <topic>{}</topic>\n", t);
      x << fmt::format("          </topics>\n        </{}>\n", kind);
    }
    x << "      </allow_rule>\n      <default>DENY</default>\n    </grant>\n";
  }
  x << "  </permissions>\n</dds>\n";
  return x.str();
}

int Keys(const std::string& profile, const std::string& out, bool force) {
  graph::GraphSpec spec;
  if (!LoadProfile(profile, &spec)) return 1;
  const fs::path dir(out);
  std::error_code ec;
  if (fs::exists(dir / "ca.pem", ec) && !force) {
    std::fprintf(stderr,
                 "deixis: %s already holds a CA (ca.pem); --force makes a new one (every host then "
                 "needs the new files)\n",
                 out.c_str());
    return 1;
  }
  if (Identities(spec).empty()) {
    std::fprintf(stderr,
                 "deixis: %s places no operator in a process of its own: nothing crosses DDS, no "
                 "keys to make\n",
                 profile.c_str());
    return 1;
  }
  const bool made = !fs::exists(dir, ec);
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir)) {
    std::fprintf(stderr, "deixis: cannot make the folder %s: %s\n", out.c_str(),
                 ec.message().c_str());
    return 1;
  }
  if (made)
    fs::permissions(dir, fs::perms::owner_all, ec);  // a folder of its own: the owner's only
  const std::string log = (dir / "openssl.log").string();
  std::remove(log.c_str());
  auto fail = [&](const Status& st) {
    std::fprintf(stderr, "deixis: %s\n", st.message().c_str());
    return 1;
  };
  const std::string ca = (dir / "ca.pem").string(), ca_key = (dir / "ca_key.pem").string();
  const std::vector<std::string> ec_key = {"-newkey", "ec", "-pkeyopt",
                                           "ec_paramgen_curve:prime256v1", "-nodes"};
  std::vector<std::string> args = {"req", "-x509"};
  args.insert(args.end(), ec_key.begin(), ec_key.end());
  args.insert(args.end(), {"-keyout", ca_key, "-out", ca, "-days", "3650", "-subj",
                           fmt::format("/O=deixis/CN={} CA", spec.transport.system)});
  if (Status st = Openssl(args, log); !st.ok()) return fail(st);
  for (const std::string& who : Identities(spec)) {
    const fs::path h = dir / who;
    fs::create_directories(h, ec);
    const std::string csr = (h / "identity.csr").string(), cert = (h / "identity.pem").string(),
                      key = (h / "identity_key.pem").string();
    const std::string subj =
        "/O=deixis/CN=" + CommonName(spec, who);  // Subject(), as openssl spells it
    args = {"req"};
    args.insert(args.end(), ec_key.begin(), ec_key.end());
    args.insert(args.end(), {"-keyout", key, "-out", csr, "-subj", subj});
    if (Status st = Openssl(args, log); !st.ok()) return fail(st);
    if (Status st = Openssl({"x509", "-req", "-in", csr, "-CA", ca, "-CAkey", ca_key,
                             "-CAcreateserial", "-out", cert, "-days", "3650"},
                            log);
        !st.ok())
      return fail(st);
    fs::remove(csr, ec);
  }
  for (const auto& [name, text] : {std::pair{std::string("governance"), GovernanceXml(spec)},
                                   std::pair{std::string("permissions"), PermissionsXml(spec)}}) {
    const std::string xml = (dir / (name + ".xml")).string(),
                      p7s = (dir / (name + ".p7s")).string();
    if (!WriteFile(xml, text)) {
      std::fprintf(stderr, "deixis: cannot write %s\n", xml.c_str());
      return 1;
    }
    if (Status st = Openssl(
            {"smime", "-sign", "-in", xml, "-text", "-out", p7s, "-signer", ca, "-inkey", ca_key},
            log);
        !st.ok())
      return fail(st);
  }
  const std::vector<std::string> ids = Identities(spec);
  std::printf("deixis keys: %s: the CA, %zu process identit%s (", out.c_str(), ids.size(),
              ids.size() == 1 ? "y" : "ies");
  for (size_t i = 0; i < ids.size(); ++i) std::printf("%s%s", i ? ", " : "", ids[i].c_str());
  std::printf(
      "), governance.p7s and permissions.p7s for domain %u; put `transport: {security: %s}` in the "
      "profile\n"
      "and copy the folder to every host without ca_key.pem, which only makes new keys\n",
      spec.transport.domain, out.c_str());
  return 0;
}

}  // namespace deixis::cli
