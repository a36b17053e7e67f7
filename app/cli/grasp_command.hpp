#pragma once
/// \file
/// \brief `pats grasp`: grasp geometry + motion planning offline on a stored organized cloud:
/// prints the proposal (type, pose, width, approach, plan) or the rejection's reason.

namespace CLI {
class App;
}

namespace pats::cli {

void addGraspCommand(CLI::App& app);  ///< pats grasp

}  // namespace pats::cli
