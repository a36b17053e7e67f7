#pragma once
/// \file
/// \brief The trial's Table I (as in the PaTS paper): one row per object, one column per scene;
/// ✓ first try, (✓) second try, ✗ failed, with each failure's reason; as Markdown and JSON.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "attempt_judge.hpp"

namespace pats::cli::trial {

struct TryRecord {
  int number = 1;  ///< 1 or 2
  Verdict verdict;
  std::string image;         ///< file name of the attempt's picture (relative to the output folder)
  double seconds = 0.0;      ///< wall time of the try
  int selection_clicks = 0;  ///< operator clicks on the selection (tap + refinements)
  /// Selection vs the truth mask when the grasp was requested; none when the try made no
  /// selection (it started with the object still in the hand, or ended before selecting).
  std::optional<double> selection_iou;
  int grasp_points = 0;        ///< grasp points tapped (another one after each rejection)
};

struct ObjectResult {
  std::string scene;
  std::string object;
  std::vector<TryRecord> tries;  ///< in order; the last one decides

  bool firstTry() const { return !tries.empty() && tries.front().verdict.success; }
  bool succeeded() const { return !tries.empty() && tries.back().verdict.success; }
  /// "✓", "(✓)" or "✗".
  std::string mark() const;
};

struct TrialSummary {
  int attempts = 0;  ///< objects tried (one attempt of the paper = one object, up to two tries)
  int first_try = 0;
  int second_try = 0;
  int failed = 0;
};

TrialSummary summarize(const std::vector<ObjectResult>& results);
/// Object rows in first-seen order, scene columns in `scenes` order.
std::string toMarkdown(const std::vector<ObjectResult>& results,
                       const std::vector<std::string>& scenes);
/// {"attempts", "first_try_successes", "second_try_successes", "failures", "table": [...]}.
nlohmann::ordered_json toJson(const std::vector<ObjectResult>& results);

}  // namespace pats::cli::trial
