// `deixis deploy PROFILE --host NAME [--print]`: what runs on one host of a deployment. It starts
// iceoryx's RouDi (with memory pools for the messages that cross processes there) when the
// profile uses shared memory and none runs, then each process the profile places on the host
// (`deixis run PROFILE --process P`), restarts a process that dies (with back-off, each restart
// reported), and stops everything on SIGTERM or SIGINT. `--print` prints what it would start and
// the generated Cyclone DDS and RouDi configurations instead.
#pragma once

#include <string>

namespace deixis::cli {

int Deploy(const std::string& profile, const std::string& host, bool print,
           const std::string& self);

}  // namespace deixis::cli
