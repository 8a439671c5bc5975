// `deixis keys PROFILE --out DIR [--force]`: the DDS Security documents of one system (issue #14),
// made with the openssl command (Debian's openssl package):
//   DIR/ca.pem, DIR/ca_key.pem      the system's CA (EC P-256, 10 years); keep ca_key.pem off the
//   robot DIR/PROCESS/identity.pem, DIR/PROCESS/identity_key.pem
//                                   one identity per process of the profile (finer than one per
//                                   host: two processes of one host get different rights), subject
//                                   CN=<system>-<process>,O=deixis, signed by the CA; a host needs
//                                   the folders of the processes it runs
//   DIR/governance.p7s              the domain's rules, signed by the CA: only authenticated
//                                   participants join; discovery, liveliness and data encrypted;
//                                   every topic's readers and writers checked against the
//                                   permissions
//   DIR/permissions.p7s             one grant per process, signed by the CA: a process may write
//   only
//                                   the topics it produces for another (so only the process that
//                                   owns the dialogue writes robot.commands) and read those it
//                                   reads from another; anything else is denied
// The profile then says `transport: {security: DIR}` (graph/profile.h): every process finds its
// process's identity there. A changed governance or permissions file no longer matches its
// signature and the process refuses to start; a participant without the system's certificates is
// not heard.
#pragma once

#include <string>

#include "graph/profile.h"
#include "graph/status.h"

namespace deixis::cli {

// The governance and permissions documents of `spec` (unsigned XML), as `keys` writes them.
std::string GovernanceXml(const graph::GraphSpec& spec);
std::string PermissionsXml(const graph::GraphSpec& spec);
// The processes that get an identity: the profile's.
std::vector<std::string> Identities(const graph::GraphSpec& spec);

int Keys(const std::string& profile, const std::string& out, bool force);

}  // namespace deixis::cli
