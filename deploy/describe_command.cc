// `deixis check` and `deixis describe`.
#include "deploy/describe_command.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <cstdio>
#include <fstream>
#include <string>

#include "deploy/cli_support.h"
#include "graph/profile.h"
#include "graph/registry.h"
#include "operators/dialogue/dialogue_logic.h"

namespace deixis::cli {

using graph::Contract;
using graph::Registry;

int Check(const std::string& path) {
  graph::GraphSpec spec;
  if (!LoadProfile(path, &spec)) return 1;
  size_t topics = 0;
  for (const auto& t : spec.topics) topics += t.producer >= 0;
  std::printf(
      "%s: ok: %zu operators, %zu topics, %zu processes on %zu hosts, %zu end-to-end "
      "deadlines\n",
      path.c_str(), spec.operators.size(), topics, spec.processes.size(), spec.hosts.size(),
      spec.end_to_end.size());
  return 0;
}

namespace {
nlohmann::json ContractJson(const Contract& c) {
  nlohmann::json j{{"type", c.type}, {"doc", c.doc}};
  j["inputs"] = nlohmann::json::array();
  for (const auto& p : c.inputs)
    j["inputs"].push_back(
        {{"name", p.name}, {"type", p.type}, {"doc", p.doc}, {"optional", p.optional}});
  j["outputs"] = nlohmann::json::array();
  for (const auto& p : c.outputs)
    j["outputs"].push_back({{"name", p.name}, {"type", p.type}, {"doc", p.doc}});
  j["params"] = nlohmann::json::array();
  for (const auto& p : c.params) {
    nlohmann::json pj{{"name", p.name},
                      {"type", std::string(graph::ParamTypeName(p.type))},
                      {"default", graph::ParamValueToString(p.default_value)},
                      {"unit", p.unit},
                      {"doc", p.doc}};
    if (p.type == graph::ParamType::kInt || p.type == graph::ParamType::kDouble) {
      pj["min"] = p.min;
      pj["max"] = p.max;
    }
    if (!p.choices.empty()) pj["choices"] = p.choices;
    j["params"].push_back(pj);
  }
  return j;
}

// The operators' reference (docs/operators.md), written from the contracts themselves so that it
// cannot drift from the code: operator_doc_test compares the file with this output.
std::string ContractsMarkdown(const std::vector<const Contract*>& all) {
  auto cell = [](std::string v) {
    for (size_t i = 0; (i = v.find('|', i)) != std::string::npos; i += 2) v.replace(i, 1, "\\|");
    return v;
  };
  std::string md =
      "# The operators and their parameters\n\n"
      "Written by `deixis describe --markdown docs/operators.md` from the operators' contracts "
      "(the\ncode's own declarations; `ctest -R operators_doc_test` fails when this file "
      "differs).\nA profile's `params:` are checked against these types and ranges before "
      "anything runs.\n";
  for (const Contract* c : all) {
    md += fmt::format("\n## {}\n\n{}\n\n", c->type, c->doc);
    if (!c->inputs.empty() || !c->outputs.empty()) {
      md += "| port | | message | |\n|---|---|---|---|\n";
      for (const auto& p : c->inputs)
        md += fmt::format("| `{}` | in{} | {} | {} |\n", p.name, p.optional ? " (optional)" : "",
                          p.type, cell(p.doc));
      for (const auto& p : c->outputs)
        md += fmt::format("| `{}` | out | {} | {} |\n", p.name, p.type, cell(p.doc));
      md += "\n";
    }
    if (c->params.empty()) {
      md += "No parameters.\n";
    } else {
      md += "| parameter | type | default | range | unit | |\n|---|---|---|---|---|---|\n";
      for (const auto& p : c->params) {
        std::string range;
        if (p.type == graph::ParamType::kInt || p.type == graph::ParamType::kDouble)
          range = fmt::format("{:g} to {:g}", p.min, p.max);
        if (!p.choices.empty()) range = fmt::format("{}", fmt::join(p.choices, ", "));
        const std::string def = graph::ParamValueToString(p.default_value);
        md +=
            fmt::format("| `{}` | {} | {} | {} | {} | {} |\n", p.name, graph::ParamTypeName(p.type),
                        def.empty() ? "(none)" : "`" + def + "`", cell(range), p.unit, cell(p.doc));
      }
    }
    if (c->type == "dialogue") {
      md +=
          "\nStates and transitions (the table the code runs on):\n\n"
          "| from | event | to | does |\n|---|---|---|---|\n";
      for (const auto& t : dialogue::kTransitions)
        md += fmt::format("| {} | {} | {} | {} |\n", dialogue::StateName(t.from), cell(t.event),
                          dialogue::StateName(t.to), cell(t.does));
    }
  }
  return md;
}

}  // namespace

int Describe(const std::string& json_path, const std::string& markdown_path) {
  nlohmann::json all = nlohmann::json::array();
  for (const Contract* c : Registry::Global().All()) {
    all.push_back(ContractJson(*c));
    std::printf("%s\n  %s\n", c->type.c_str(), c->doc.c_str());
    for (const auto& p : c->inputs)
      std::printf("  in   %-14s %-16s %s%s\n", p.name.c_str(), p.type.c_str(), p.doc.c_str(),
                  p.optional ? " (optional)" : "");
    for (const auto& p : c->outputs)
      std::printf("  out  %-14s %-16s %s\n", p.name.c_str(), p.type.c_str(), p.doc.c_str());
    for (const auto& p : c->params) {
      std::string range;
      if (p.type == graph::ParamType::kInt || p.type == graph::ParamType::kDouble)
        range = fmt::format(" [{:g}, {:g}]", p.min, p.max);
      if (!p.choices.empty()) range = fmt::format(" {{{}}}", fmt::join(p.choices, ", "));
      std::printf("  par  %-14s %-6s = %s%s%s  %s\n", p.name.c_str(),
                  std::string(graph::ParamTypeName(p.type)).c_str(),
                  graph::ParamValueToString(p.default_value).c_str(), range.c_str(),
                  p.unit.empty() ? "" : (" " + p.unit).c_str(), p.doc.c_str());
    }
    if (c->type == "dialogue") {
      // The state machine, from the table the code runs on.
      std::printf("  states and transitions:\n");
      for (const auto& t : dialogue::kTransitions)
        std::printf("    %-11s --%-20s--> %-11s %s\n", dialogue::StateName(t.from), t.event,
                    dialogue::StateName(t.to), t.does);
    }
    std::printf("\n");
  }
  if (!json_path.empty() && !WriteJson(json_path, all)) return 1;
  if (!markdown_path.empty() &&
      !WriteText(markdown_path, ContractsMarkdown(Registry::Global().All())))
    return 1;
  return 0;
}

}  // namespace deixis::cli
