// An exclusive advisory lock on a file (flock), held for the lifetime of the object: two runs that
// would write into the same output folder (two `deixis run profiles/sim.yaml --fast` at once write
// the same ground truth and speech files) find out at start instead of mixing their outputs.
#pragma once

#include <memory>
#include <string>

#include "graph/status.h"

namespace deixis::graph {

class FileLock {
 public:
  // Creates `path` (and its folder) if missing and locks it; FailedPrecondition, naming the
  // process that holds it, when another lock (any process, or another FileLock here) has it.
  static Status Acquire(const std::string& path, std::unique_ptr<FileLock>* out);
  ~FileLock();
  FileLock(const FileLock&) = delete;
  FileLock& operator=(const FileLock&) = delete;

 private:
  explicit FileLock(int fd) : fd_(fd) {}
  int fd_;
};

}  // namespace deixis::graph
