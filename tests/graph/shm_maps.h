// Where an address lies in this process: inside a mapping of a /dev/shm file (which segment, at
// which offset), from /proc/self/maps. Two processes that see the same segment and offset see
// the same bytes: the proof that a message crossed without a copy.
#pragma once

#include <cinttypes>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

namespace deixis::testing {

inline bool ShmOffset(const void* p, std::string* segment, size_t* offset) {
  std::ifstream maps("/proc/self/maps");
  const uintptr_t a = reinterpret_cast<uintptr_t>(p);
  for (std::string line; std::getline(maps, line);) {
    uintptr_t lo = 0, hi = 0, file_off = 0;
    char perms[8] = {0};
    char path[512] = {0};
    if (std::sscanf(line.c_str(), "%" SCNxPTR "-%" SCNxPTR " %7s %" SCNxPTR " %*s %*s %511s", &lo,
                    &hi, perms, &file_off, path) < 4)
      continue;
    if (a < lo || a >= hi) continue;
    const std::string file = path;
    if (file.rfind("/dev/shm/", 0) != 0) return false;
    *segment = file;
    *offset = a - lo + file_off;
    return true;
  }
  return false;
}

}  // namespace deixis::testing
