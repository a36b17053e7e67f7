#pragma once
/// \file
/// \brief `pats trial`: the Table I trial on the simulated robot — pats-sim and
/// pats-executor as child processes, a simulated operator tapping from the simulator's truth,
/// success judged from physics; Markdown + JSON table and one image per attempt.

namespace CLI {
class App;
}

namespace pats::cli {

void addTrialCommand(CLI::App& app);  ///< pats trial

}  // namespace pats::cli
