#pragma once

#include <chrono>
#include <optional>

namespace pats::sim {

/// \brief Keeps simulation time in step with wall-clock time × speed.
///
/// A driver loop steps the physics by a slice and calls waitFor(sim.time()); the pacer sleeps
/// until the wall clock has caught up. speed 1 is real time, 4 is four times faster, and 0 (or
/// any non-positive or non-finite value) runs as fast as the machine can. One pacer per loop:
/// waitFor() from one thread; simTimeAt() and speed() (const, no state changes) from any.
class RealTimePacer {
 public:
  /// \brief `speed` = simulated seconds per wall-clock second; `start_sim_time_s` = sim time now.
  explicit RealTimePacer(double speed, double start_sim_time_s = 0.0);
  /// \brief Sleeps until the wall clock reaches the moment matching `sim_time_s`.
  /// Returns how far the simulation lags behind (s of sim time, 0 if on time).
  double waitFor(double sim_time_s);
  /// \brief The speed this pacer keeps (0 = unpaced).
  double speed() const { return speed_; }
  /// \brief The simulation time (s) the pace schedules for wall instant `wall`: start +
  /// speed · (wall − construction); nullopt when unpaced. The simulation itself may lag it.
  std::optional<double> simTimeAt(std::chrono::steady_clock::time_point wall) const;

 private:
  double speed_;
  double start_sim_time_s_;
  std::chrono::steady_clock::time_point start_wall_;
};

}  // namespace pats::sim
