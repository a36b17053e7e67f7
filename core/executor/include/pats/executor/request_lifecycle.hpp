#pragma once
/// \file
/// \brief What happens to a request on the robot side from its receipt to its result, and the
/// one place where request state lives: the request being planned, the plan awaiting
/// confirmation, the confirmed plan waiting for the execution thread, the request being
/// executed, and what the hand holds. The robot-side mirror of session::Workflow.
///
/// Requests are named by station and id (RequestRef): each station has at most one plan
/// awaiting confirmation, and a confirm or cancel from another station is refused
/// (kWrongStation). A STOP (any station) or the loss of the confirming station latches the
/// lifecycle: nothing is admitted or confirmed (kLatched) until resume().
///
/// Lifecycle. admit() starts planning a request (or refuses it: latched, busy, hand full or
/// empty);
/// planning ends in planningRejected() or proposed(), and only proposed() replaces a plan still
/// awaiting confirmation (superseded), so a request that fails never costs the operator a valid
/// plan, which stays confirmable while the next one is planned. confirm() turns the plan into the confirmed one (refused when another request
/// runs, the plan is unknown, expired, or the arm moved away from its start); the execution
/// thread takes it (takeConfirmed()) and reports executionEnded(). cancel() drops a plan, marks a
/// planning request aborted, or asks the executor to abort the running one; stop() drops the plan
/// and marks planning aborted (the executor has already stopped the arm). Every decision is
/// reported on the StatusBoard at once.
///
/// Threading: none of its own and no I/O; not thread-safe. The executor calls it under one
/// mutex. Times are passed in (`now`), so tests drive it with exact expectations.

#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <variant>

#include "pats/executor/request_intake.hpp"
#include "pats/executor/status_board.hpp"
#include "pats/executor/task_planner.hpp"
#include "pats/executor/trajectory_building.hpp"
#include "pats/executor/vocabulary.hpp"

namespace pats::executor {

/// \brief A plan awaiting (or under) confirmation.
struct PendingPlan {
  RequestRef request;
  PlanKind kind = PlanKind::kGrasp;
  Clock::time_point expiry;  ///< a confirm after this is refused (executor clock)
  std::variant<PlannedGrasp, PlannedPlace> plan;
};

/// \brief Why an execution ended early: kFailed, kCancelled or kStopped, and a sentence.
struct ExecutionFailure {
  Result result = Result::kFailed;
  std::string message;
};

/// \brief What the executor must do after a cancel.
enum class CancelEffect {
  kNone,            ///< handled here (plan dropped, planning marked aborted, or refused)
  kAbortExecution,  ///< the request is being executed: abort its motion
};

class RequestLifecycle {
 public:
  /// \param board receives every status change; it outlives the lifecycle.
  /// \param plan_start_tolerance rad: a confirm is refused if the arm moved farther than this
  /// from the plan's start.
  RequestLifecycle(StatusBoard& board, double plan_start_tolerance);

  // ---- planning ----
  /// \brief Checks common to both kinds before planning (kLatched while latched; kBusy while a
  /// request is confirmed or executed; kHandFull for a grasp while holding, kHandEmpty for a
  /// place with an empty hand); on success planning of `request` starts (a plan awaiting
  /// confirmation stays until proposed()).
  std::optional<Rejection> admit(const RequestRef& request, PlanKind kind);
  /// \brief After planning (and before it starts): kExpired past `expiry`, kInvalid when
  /// `request` was cancelled or stopped meanwhile, kLatched, kBusy when another plan was
  /// confirmed meanwhile.
  std::optional<Rejection> checkAfterPlanning(const RequestRef& request, Clock::time_point expiry,
                                              Clock::time_point now) const;
  /// \brief `request` gets no plan: the status ends it (REJECTED) when it was being planned,
  /// and only records the rejection otherwise (the running request is not disturbed).
  void planningRejected(const RequestRef& request, const Rejection& why);
  /// \brief The plan of the request being planned awaits confirmation; it supersedes that
  /// station's previous one.
  void proposed(PendingPlan plan, std::string_view summary);
  /// \brief The grasp whose object the hand holds, or null.
  const PlannedGrasp* held() const { return held_ ? &*held_ : nullptr; }
  /// \brief At start-up: the hand holds `object` (recovered, not grasped by this process).
  void recoverHeld(PlannedGrasp object, std::string_view message);

  // ---- commands ----
  /// \brief A confirm or cancel refused where it was read (Command::invalid).
  void refused(const Command& command);
  /// \brief Confirms the plan of `command` if it may run now, from `arm` (the measured state);
  /// `station_alive`: the confirming station's heartbeat is fresh (the deadman can watch it).
  /// True when it became the confirmed plan (the execution thread takes it).
  bool confirm(const Command& command, Clock::time_point now, const std::optional<ArmState>& arm,
               bool station_alive);
  CancelEffect cancel(const Command& command);
  /// \brief After the executor stopped the arm for `command` (a STOP): planning is aborted,
  /// every plan awaiting confirmation dropped, the lifecycle latched; `grasped` is what the hand
  /// reports (nullopt: unknown).
  void stop(const Command& command, std::optional<bool> grasped);
  /// \brief After the executor stopped the arm because `station`, whose request was executed,
  /// stopped beating: as stop(), latched kStationLost.
  void stationLost(StationId station, std::string_view station_name, std::optional<bool> grasped);
  /// \brief Releases the latch (true), or says why not (false: not latched).
  bool resume(const Command& command);
  Latch latch() const { return latch_; }

  // ---- execution ----
  bool hasConfirmed() const { return confirmed_.has_value(); }
  /// \brief The confirmed plan, now being executed (nullopt when there is none).
  std::optional<PendingPlan> takeConfirmed();
  /// \brief True from a confirm until the execution ended.
  bool executing() const { return !executing_.empty(); }
  /// \brief The request being executed (empty when none).
  const RequestRef& executingRequest() const { return executing_; }
  /// \brief The execution of `job` ended: succeeded without `failure`; `grasped` is what the
  /// hand reports and decides what it holds after a failure.
  void executionEnded(const PendingPlan& job, const std::optional<ExecutionFailure>& failure,
                      bool grasped);
  /// \brief The execution of `request` broke off with an error (FAILED with `message`); what
  /// the hand holds is left as it was.
  void executionError(const RequestRef& request, const std::string& message, bool grasped);

 private:
  bool holding() const;
  /// The station that owns a planned, pending or executing request `id` other than `station`.
  std::optional<StationId> otherOwner(const RequestRef& request) const;
  void dropPending(Result result, const std::string& message, bool hand_holds);
  void latchWith(Latch latch, StationId station, std::uint64_t command, const std::string& message);

  StatusBoard& board_;
  double plan_start_tolerance_;
  std::map<StationId, PendingPlan> pending_;  // one per station
  std::optional<PendingPlan> confirmed_;
  RequestRef planning_;
  bool planning_aborted_ = false;
  RequestRef executing_;
  std::optional<PlannedGrasp> held_;  // what the hand holds (from its grasp plan)
  Latch latch_ = Latch::kNone;
};

}  // namespace pats::executor
