#include <mambosim/control/registry.h>

#include <mambosim/control/baselines.h>

#include <algorithm>
#include <deque>
#include <mutex>
#include <set>
#include <stdexcept>

namespace mambosim {

namespace {

struct Registry {
  // The shipped baselines are registered from the start (docs/design.md §5.3).
  Registry() {
    for (auto& f : BaselineControllerFactories()) entries.push_back(std::move(f));
  }
  std::mutex mutex;
  std::deque<ControllerFactory> entries;  // a deque: pointers to entries survive later additions
};

Registry& TheRegistry() {
  static Registry r;
  return r;
}

bool IsName(const std::string& s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_';
  });
}

}  // namespace

void RegisterController(ControllerFactory factory) {
  if (!IsName(factory.type))
    throw std::invalid_argument("controller type '" + factory.type + "': expected letters, digits and _");
  if (factory.type == "pid" || factory.type == "tgelqr")
    throw std::invalid_argument("controller type '" + factory.type + "' is built in");
  if (!factory.make) throw std::invalid_argument("controller type '" + factory.type + "': no factory function");
  std::set<std::string> names;
  for (const auto& p : factory.parameters) {
    if (!IsName(p.name))
      throw std::invalid_argument("controller type '" + factory.type + "': parameter '" + p.name +
                                  "': expected letters, digits and _");
    if (!names.insert(p.name).second)
      throw std::invalid_argument("controller type '" + factory.type + "': parameter '" + p.name + "' declared twice");
    if (!(p.min <= p.default_value && p.default_value <= p.max))
      throw std::invalid_argument("controller type '" + factory.type + "': parameter '" + p.name +
                                  "': default outside [min, max]");
  }
  Registry& r = TheRegistry();
  const std::lock_guard<std::mutex> lock(r.mutex);
  for (const auto& e : r.entries)
    if (e.type == factory.type)
      throw std::invalid_argument("controller type '" + factory.type + "' is registered already");
  r.entries.push_back(std::move(factory));
}

const ControllerFactory* FindRegisteredController(const std::string& type) {
  Registry& r = TheRegistry();
  const std::lock_guard<std::mutex> lock(r.mutex);
  for (const auto& e : r.entries)
    if (e.type == type) return &e;
  return nullptr;
}

std::vector<std::string> RegisteredControllerTypes() {
  Registry& r = TheRegistry();
  const std::lock_guard<std::mutex> lock(r.mutex);
  std::vector<std::string> types;
  for (const auto& e : r.entries) types.push_back(e.type);
  return types;
}

}  // namespace mambosim
