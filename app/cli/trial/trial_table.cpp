#include "trial_table.hpp"

#include <algorithm>
#include <cstdio>
#include <sstream>

namespace pats::cli::trial {
namespace {

// Markdown table cells must not contain a bare '|'.
std::string cell(std::string text) {
  for (std::size_t i = 0; (i = text.find('|', i)) != std::string::npos; i += 2)
    text.replace(i, 1, "\\|");
  return text;
}

}  // namespace

std::string ObjectResult::mark() const {
  if (firstTry()) return "✓";
  if (succeeded()) return "(✓)";
  return "✗";
}

TrialSummary summarize(const std::vector<ObjectResult>& results) {
  TrialSummary s;
  for (const auto& r : results) {
    ++s.attempts;
    if (r.firstTry()) {
      ++s.first_try;
    } else if (r.succeeded()) {
      ++s.second_try;
    } else {
      ++s.failed;
    }
  }
  return s;
}

std::string toMarkdown(const std::vector<ObjectResult>& results,
                       const std::vector<std::string>& scenes) {
  std::vector<std::string> objects;
  for (const auto& r : results) {
    if (std::find(objects.begin(), objects.end(), r.object) == objects.end())
      objects.push_back(r.object);
  }
  std::ostringstream out;
  out << "| object |";
  for (const auto& s : scenes) out << ' ' << s << " |";
  out << "\n|---|";
  for (std::size_t i = 0; i < scenes.size(); ++i) out << "---|";
  out << '\n';
  for (const auto& object : objects) {
    out << "| " << object << " |";
    for (const auto& scene : scenes) {
      const auto it = std::find_if(results.begin(), results.end(), [&](const ObjectResult& r) {
        return r.scene == scene && r.object == object;
      });
      out << ' ' << (it == results.end() ? std::string("–") : it->mark()) << " |";
    }
    out << '\n';
  }
  const TrialSummary s = summarize(results);
  out << "\n"
      << s.first_try << " / " << s.attempts << " at the first try, " << s.second_try
      << " at the second, " << s.failed << " failed.\n";
  bool heading = false;
  for (const auto& r : results) {
    for (const auto& t : r.tries) {
      if (t.verdict.success && t.verdict.disturbed.empty()) continue;
      if (!heading) {
        out << "\n| scene | object | try | result | reason / notes |\n|---|---|---|---|---|\n";
        heading = true;
      }
      std::string notes = t.verdict.reason;
      for (const auto& d : t.verdict.disturbed) notes += (notes.empty() ? "" : "; ") + d;
      out << "| " << r.scene << " | " << r.object << " | " << t.number << " | "
          << (t.verdict.success ? "✓" : "✗") << " | " << cell(notes) << " |\n";
    }
  }
  return out.str();
}

nlohmann::ordered_json toJson(const std::vector<ObjectResult>& results) {
  const TrialSummary s = summarize(results);
  nlohmann::ordered_json j;
  j["attempts"] = s.attempts;
  j["first_try_successes"] = s.first_try;
  j["second_try_successes"] = s.second_try;
  j["failures"] = s.failed;
  auto& table = j["table"] = nlohmann::ordered_json::array();
  for (const auto& r : results) {
    nlohmann::ordered_json row;
    row["scene"] = r.scene;
    row["object"] = r.object;
    row["mark"] = r.mark();
    row["result"] = r.firstTry() ? "first_try" : r.succeeded() ? "second_try" : "failed";
    auto& tries = row["tries"] = nlohmann::ordered_json::array();
    for (const auto& t : r.tries) {
      nlohmann::ordered_json tj;
      tj["try"] = t.number;
      tj["success"] = t.verdict.success;
      tj["reason"] = t.verdict.reason;
      tj["lifted"] = t.verdict.lifted;
      tj["released"] = t.verdict.released;
      tj["upright"] = t.verdict.upright;
      tj["on_table"] = t.verdict.on_table;
      tj["at_target"] = t.verdict.at_target;
      tj["target_error_m"] = t.verdict.target_error_m
                                 ? nlohmann::ordered_json(*t.verdict.target_error_m)
                                 : nlohmann::ordered_json();
      tj["disturbed"] = t.verdict.disturbed;
      tj["selection_clicks"] = t.selection_clicks;
      tj["selection_iou"] = t.selection_iou ? nlohmann::ordered_json(*t.selection_iou) : nlohmann::ordered_json();
      tj["grasp_points"] = t.grasp_points;
      tj["image"] = t.image;
      tj["seconds"] = t.seconds;
      tries.push_back(std::move(tj));
    }
    table.push_back(std::move(row));
  }
  return j;
}

}  // namespace pats::cli::trial
