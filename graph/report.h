// The run report: JSON for scripts (`deixis run --report FILE.json`) and a short summary for people.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "graph/executor.h"

namespace deixis::graph {

nlohmann::json ReportToJson(const RunReport& r);
std::string ReportSummary(const RunReport& r);

}  // namespace deixis::graph
