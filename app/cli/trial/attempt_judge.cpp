#include "attempt_judge.hpp"

#include <cmath>
#include <cstdio>

namespace pats::cli::trial {
namespace {

std::string metres(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3f m", value);
  return text;
}

std::string where(const Vec3& p) {
  char text[64];
  std::snprintf(text, sizeof text, "(%.2f, %.2f, %.2f)", p[0], p[1], p[2]);
  return text;
}

double horizontal(const Vec3& a, const Vec3& b) { return std::hypot(a[0] - b[0], a[1] - b[1]); }

}  // namespace

Verdict judgeAttempt(const AttemptObservation& o, const JudgeTolerances& tol) {
  Verdict v;
  const auto fail = [&](const std::string& why) {
    v.reason = o.workflow_error.empty() ? why : o.workflow_error + " (" + why + ")";
    return v;
  };
  const TruthObject* start = o.before.find(o.object);
  if (start == nullptr) return fail("no object " + o.object + " in the scene");
  if (o.after_place) {
    for (const auto& other : o.after_place->objects) {
      if (other.name == o.object) continue;
      const TruthObject* was = o.before.find(other.name);
      if (was == nullptr) continue;
      const double moved = std::hypot(horizontal(other.position, was->position),
                                      other.position[2] - was->position[2]);
      if (was->upright && !other.upright) {
        v.disturbed.push_back(other.name + " knocked over");
      } else if (moved >= tol.disturbed_m) {
        v.disturbed.push_back(other.name + " moved " + metres(moved));
      }
    }
  }
  if (!o.after_grasp) return fail("not grasped");
  const TruthObject* held = o.after_grasp->find(o.object);
  if (held == nullptr) return fail("object lost after the grasp");
  // Held by both finger pads and away from where it stood: it left its support. (The carry
  // pose may be lower than an upper shelf, so "lifted" is not a rise in height.)
  const double moved = std::hypot(horizontal(held->position, start->position),
                                  held->position[2] - start->position[2]);
  v.lifted = o.after_grasp->held_object == o.object && moved >= tol.lift_m;
  if (!v.lifted) {
    if (o.after_grasp->held_object != o.object) return fail("not in the hand after the grasp");
    return fail("held but moved only " + metres(moved));
  }
  if (!o.after_place) return fail("not placed");
  const TruthObject* end = o.after_place->find(o.object);
  if (end == nullptr) return fail("object lost after the place");
  v.released = o.after_place->held_object != o.object;
  if (!v.released) return fail("still in the hand after the place");
  const double bottom = end->position[2] - end->half_extents[2];
  v.upright = end->upright;
  v.on_table = std::abs(bottom - o.after_place->table_height) <= tol.table_contact_m;
  if (o.target) {
    v.target_error_m = horizontal(end->position, *o.target);
    v.at_target = *v.target_error_m <= tol.target_radius_m;
  }
  if (!v.upright) return fail("fell over, lies at " + where(end->position));
  if (!v.on_table) {
    return fail("not on the table (at " + where(end->position) + ", bottom " +
                metres(bottom - o.after_place->table_height) + " from its top)");
  }
  if (!o.target) return fail("no place target");
  if (!v.at_target) return fail(metres(*v.target_error_m) + " from the target");
  if (!o.workflow_error.empty()) {
    v.reason = o.workflow_error + " (though the object stands at the target)";
    return v;
  }
  v.success = true;
  return v;
}

}  // namespace pats::cli::trial
