#pragma once
/// \file
/// \brief Registers `pats faults` (the fail-safe scenarios on the simulated robot) and
/// `pats fault-station` (the scripted station those scenarios start and kill).

namespace CLI {
class App;
}

namespace pats::cli {

void addFaultsCommands(CLI::App& app);

}  // namespace pats::cli
