// Short labels of run directories (run_labels.h).

#include "run_labels.h"

#include <algorithm>
#include <filesystem>
#include <map>
#include <set>

#include <fmt/format.h>

#include <mambosim/io/yaml.h>

namespace mambosim::app {
namespace {
namespace fs = std::filesystem;

std::string DirName(const std::string& dir) {
  const fs::path p = fs::path(dir).lexically_normal();
  const std::string name = (p.has_filename() ? p.filename() : p.parent_path().filename()).string();
  return name.empty() ? dir : name;
}

}  // namespace

std::vector<std::string> ShortLabels(const std::vector<LabelledRun>& runs) {
  std::set<std::string> scenarios, controllers;
  for (const auto& r : runs) {
    scenarios.insert(r.scenario);
    controllers.insert(r.controller);
  }
  std::vector<std::string> differ;
  std::vector<std::map<std::string, std::string>> flat(runs.size());
  if (scenarios.size() <= 1) {
    std::set<std::string> keys;
    for (std::size_t i = 0; i < runs.size(); ++i) {
      const fs::path resolved = fs::path(runs[i].dir) / "resolved.yaml";
      if (!fs::exists(resolved)) continue;
      for (auto& [k, v] : yaml::FlattenFile(resolved.string())) {
        keys.insert(k);
        flat[i].emplace(k, v);
      }
    }
    for (const auto& k : keys) {
      if (k == "name" || (controllers.size() > 1 && k.rfind("controller.", 0) == 0)) continue;
      std::set<std::string> values;
      for (const auto& f : flat) values.insert(f.count(k) ? f.at(k) : "");
      if (values.size() > 1) differ.push_back(k);
    }
  }
  std::vector<std::string> labels;
  bool too_long = differ.size() > kMaxLabelKeys;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    std::string l = scenarios.size() > 1 ? fmt::format("{}, {}", runs[i].scenario, runs[i].controller) : runs[i].controller;
    for (const auto& k : differ) l += fmt::format(", {}={}", k, flat[i].count(k) ? flat[i].at(k) : "");
    too_long = too_long || l.size() > kMaxLabelLength;
    labels.push_back(std::move(l));
  }
  if (too_long)
    for (std::size_t i = 0; i < runs.size(); ++i) labels[i] = DirName(runs[i].dir);
  if (std::set<std::string>(labels.begin(), labels.end()).size() < labels.size())
    for (std::size_t i = 0; i < labels.size(); ++i) labels[i] += fmt::format(" #{}", i + 1);
  return labels;
}

}  // namespace mambosim::app
