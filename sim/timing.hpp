// sim/timing.hpp: wall-clock instrumentation of episodes and backends, for benchmarks
// (bench/) and profiles ((%profile), scheme/profile_glue.cpp). Not part of the simulation's
// contract (sim/sim.hpp): nothing here enters a RunRecord, and records are identical with
// timing on.
#pragma once

#include "sim/sim.hpp"

namespace evo::sim {

/// Wall-clock split of runs, for benchmarks. Not part of RunRecord: timing is
/// not deterministic. Accumulates over the runs it is passed to.
struct StepTiming {
  long steps = 0;                  ///< dWorldStep calls timed
  double total_seconds = 0.0;      ///< time in the step loop (sensors, genomes, motors, collision, step, records)
  double world_step_seconds = 0.0; ///< of which inside dWorldStep
  double genome_seconds = 0.0;     ///< of which evaluating the controller's genomes
};

/// run_episode, also accumulating wall-clock timing into `*timing` (four clock
/// reads per step more). Same record as run_episode.
RunRecord run_episode_timed(const TaskDef& task, const evo::Controller& controller, StepTiming* timing,
                            FrameSink* sink = nullptr);

/// Wall-clock split of a backend's work since set_timing(true), summed over its workers:
/// for benchmarks, never part of a RunRecord.
struct EvaluatorTiming {
  StepTiming steps;              ///< the step loops of every episode
  double episode_seconds = 0.0;  ///< whole episodes: checks, world build and teardown, step loop
  long episodes = 0;             ///< episodes run
  /// Adds another split to this one.
  EvaluatorTiming& operator+=(const EvaluatorTiming& o);
};

}  // namespace evo::sim
