#pragma once
/// \file
/// \brief How the executor hands a motion to the driver so that the arm comes to rest by
/// itself when the executor dies (docs/interfaces.md §5): never the whole motion, but short
/// chunks — the next `horizon` of the motion followed by a stop tail that brings every joint to
/// rest within its deceleration limit — each replacing the previous one before that one's tail
/// begins. Pure functions; no threads, no I/O.
///
/// Units: s, rad, rad/s, rad/s². Joint order: the model's. Interpolation between waypoints is the
/// driver's: cubic Hermite on positions and velocities (exact for the stop tail's parabolas).

#include <Eigen/Core>

#include "pats/motion/time_parameterization.hpp"

namespace pats::executor {

/// \brief A trajectory's state at one instant.
struct MotionSample {
  Eigen::VectorXd position;
  Eigen::VectorXd velocity;
  Eigen::VectorXd acceleration;
};

/// \brief The state of `motion` at `t` (clamped to [0, duration]): cubic Hermite between the
/// waypoints (linear where velocities are absent), accelerations interpolated linearly between
/// the waypoint accelerations (zero where absent). \throws std::invalid_argument for an empty
/// motion.
MotionSample sampleMotion(const motion::Trajectory& motion, double t);

/// \brief From `position` moving at `velocity`, every joint decelerating uniformly so that all
/// stop together, the slowest-stopping joint at its `max_deceleration` (all > 0). Times from 0
/// (the start state itself is the first point); rest at the last point. `sample_period` spaces
/// the points. A state already at rest gives the one point.
motion::Trajectory stopTail(const Eigen::VectorXd& position, const Eigen::VectorXd& velocity,
                            const Eigen::VectorXd& max_deceleration, double sample_period = 0.05);

/// \brief Chunking of a motion.
struct StreamParams {
  double horizon = 0.3;  ///< s of the motion per chunk, before its stop tail
  double period = 0.1;   ///< s between chunks (< horizon: each replaces its predecessor in time)
  /// Fraction of each joint's acceleration limit a stop tail decelerates at.
  double decelerationScale = 0.9;
};

/// \brief One chunk: times count from 0 at the chunk's start (`from` in the motion).
struct MotionChunk {
  motion::Trajectory trajectory;
  double from = 0.0;         ///< s, where in the motion the chunk starts
  double until = 0.0;        ///< s, where in the motion the chunk's own part ends (its tail begins)
  bool reachesEnd = false;   ///< the chunk contains the motion's end (and no tail)
};

/// \brief The part of `motion` from `from` for `params.horizon` (its waypoints in between, the
/// samples at both ends), then — unless it reaches the end of the motion — a stop tail from the
/// state at its end. \throws std::invalid_argument for an empty motion or a negative `from`.
MotionChunk motionChunk(const motion::Trajectory& motion, double from, const StreamParams& params,
                        const Eigen::VectorXd& max_deceleration);

}  // namespace pats::executor
