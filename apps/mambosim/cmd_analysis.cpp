// gains, reference.

#include "commands.h"

namespace mambosim::app {

void AddAnalysisCommands(CLI::App& /*app*/) {}

}  // namespace mambosim::app
