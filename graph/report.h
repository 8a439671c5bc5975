// The run report: JSON for scripts (`deixis run --report FILE.json`) and a short summary for
// people.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "graph/executor.h"

namespace deixis::graph {

nlohmann::json ReportToJson(const RunReport& r);
std::string ReportSummary(const RunReport& r);

}  // namespace deixis::graph
