// A stranger on the robot's DDS domain (security_test.sh): a plain participant, no credentials,
// that knows the system's name and topic and commands the robot to drive to (1.23, 0, 1.77) every
// 100 ms, in both envelopes (the fixed one of one host, the variable one between hosts).
//   intruder DOMAIN SYSTEM ADDRESS SECONDS [PEER...]
// ADDRESS is its own interface's; it looks for the system at the PEERs (default: ADDRESS).
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>

#include "graph/dds_transport.h"
#include "messages/messages.h"

int main(int argc, char** argv) {
  if (argc < 5) {
    std::fprintf(stderr, "usage: intruder DOMAIN SYSTEM ADDRESS SECONDS [PEER...]\n");
    return 2;
  }
  namespace dds = deixis::graph::dds;
  dds::Options o;
  o.domain = static_cast<uint32_t>(std::atoi(argv[1]));
  o.system = argv[2];
  o.address = argv[3];
  o.peers = {argv[3]};
  for (int k = 5; k < argc; ++k) o.peers.push_back(argv[k]);
  o.shared_memory = false;
  std::unique_ptr<dds::Participant> p;
  if (auto st = dds::Participant::Create(o, &p, nullptr); !st.ok()) {
    std::printf("error %s\n", st.message().c_str());
    return 1;
  }
  std::unique_ptr<dds::Writer> fixed, var;
  if (!p->CreateWriter("robot.commands", 4096, &fixed).ok() ||
      !p->CreateWriter("robot.commands", 4096, &var, {}, nullptr, true).ok()) {
    std::printf("error: no writer\n");
    return 1;
  }
  const auto until =
      std::chrono::steady_clock::now() + std::chrono::duration<double>(std::atof(argv[4]));
  int sent = 0;
  for (uint32_t id = 7000; std::chrono::steady_clock::now() < until; ++id) {
    flatbuffers::FlatBufferBuilder fbb;
    const deixis::msg::Vec3 goal(1.23f, 0.0f, 1.77f);
    auto hdr = deixis::msg::CreateHeader(fbb, static_cast<uint64_t>(id), 0);
    fbb.Finish(
        deixis::msg::CreateRobotCommand(fbb, hdr, id, deixis::msg::RobotAction::DriveTo, &goal));
    if (fixed->Write(fbb.GetBufferPointer(), fbb.GetSize()).ok() &&
        var->Write(fbb.GetBufferPointer(), fbb.GetSize()).ok())
      ++sent;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  std::printf("sent %d DriveTo commands\n", sent);
  return 0;
}
