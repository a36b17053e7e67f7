#include "pats/sim/real_time_pacer.hpp"

#include <cmath>
#include <thread>

namespace pats::sim {

RealTimePacer::RealTimePacer(double speed, double start_sim_time_s)
    : speed_(std::isfinite(speed) && speed > 0.0 ? speed : 0.0),
      start_sim_time_s_(start_sim_time_s),
      start_wall_(std::chrono::steady_clock::now()) {}

std::optional<double> RealTimePacer::simTimeAt(std::chrono::steady_clock::time_point wall) const {
  if (speed_ == 0.0) return std::nullopt;
  return start_sim_time_s_ + speed_ * std::chrono::duration<double>(wall - start_wall_).count();
}

double RealTimePacer::waitFor(double sim_time_s) {
  if (speed_ == 0.0) return 0.0;
  const std::chrono::duration<double> wall_due((sim_time_s - start_sim_time_s_) / speed_);
  const auto due = start_wall_ + std::chrono::duration_cast<std::chrono::steady_clock::duration>(wall_due);
  const auto now = std::chrono::steady_clock::now();
  if (due > now) {
    std::this_thread::sleep_until(due);
    return 0.0;
  }
  return std::chrono::duration<double>(now - due).count() * speed_;
}

}  // namespace pats::sim
