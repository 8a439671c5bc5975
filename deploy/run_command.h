// `deixis run PROFILE` and `deixis record PROFILE --out FILE`: run the graph (or one process of
// it), print what happens as it happens, score a simulated user's episode, report.
#pragma once

#include <string>
#include <vector>

namespace deixis::cli {

int Run(const std::string& path, const std::string& process, bool fast, const std::string& report,
        double duration, bool quiet, std::string record_out = "",
        std::vector<std::string> record_topics = {}, bool visualize = false);

}  // namespace deixis::cli
