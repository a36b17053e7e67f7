#pragma once
/// \file
/// \brief Each `pats` subcommand registers itself on the CLI11 app; main() calls them in turn.

namespace CLI {
class App;
}

namespace pats::cli {

void addSaliencyCommand(CLI::App& app);  ///< pats saliency
void addUcmCommand(CLI::App& app);       ///< pats ucm
void addEvalCommand(CLI::App& app);      ///< pats eval
void addBenchCommand(CLI::App& app);     ///< pats bench

}  // namespace pats::cli
