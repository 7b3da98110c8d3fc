#include <mambosim/sim/status.h>

#include <array>

namespace mambosim {

namespace {

// In RunStatus's order.
constexpr std::array<const char*, 9> kStatusNames = {"completed",         "diverged",     "crashed",
                                                     "integrator_failed", "controller_failed", "landed",
                                                     "config_error",      "io_error",     "error"};

}  // namespace

std::string ToString(RunStatus status) {
  const auto i = static_cast<std::size_t>(status);
  return i < kStatusNames.size() ? kStatusNames[i] : "unknown";
}

std::optional<RunStatus> ParseRunStatus(std::string_view name) {
  for (std::size_t i = 0; i < kStatusNames.size(); ++i)
    if (name == kStatusNames[i]) return static_cast<RunStatus>(i);
  return std::nullopt;
}

}  // namespace mambosim
