#pragma once
/// \file
/// \brief `pats clicks`: the one-tap benchmark (ALGORITHMS.md §4) — a simulated operator on
/// PaTS against GrabCut, on image/ground-truth folders or labelled mOSD clouds.

namespace CLI {
class App;
}

namespace pats::cli {

void addClicksCommand(CLI::App& app);  ///< pats clicks

}  // namespace pats::cli
