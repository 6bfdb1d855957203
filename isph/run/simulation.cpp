#include "isph/run/simulation.hpp"

#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <cstdio>
#include <iomanip>
#include <sstream>

#include "coupling/case/restart_identity.hpp"
#include "isph/io/atomic_file.hpp"
#include "coupling/discretisation/particle_layout.hpp"
#include "isph/diagnostics/volumes.hpp"
#include "isph/io/checkpoint.hpp"
#include "isph/io/particle_snapshot.hpp"
#include "isph/projection/isph_solver.hpp"
#include "isph/run/run_outputs.hpp"
#include "isph/run/steady_state.hpp"
#include "isph/setup/initial_particles.hpp"
#include "isph/setup/seepage_start.hpp"

#ifdef _OPENMP
#include <omp.h>
#endif

namespace isph {

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

std::atomic<int> pending_signal{0};
extern "C" void remember_signal(int signal) { pending_signal = signal; }

/// Installs the SIGINT/SIGTERM handlers for the lifetime of a run.
class SignalGuard {
 public:
  SignalGuard() {
    pending_signal = 0;
    previous_int_ = std::signal(SIGINT, remember_signal);
    previous_term_ = std::signal(SIGTERM, remember_signal);
  }
  ~SignalGuard() {
    std::signal(SIGINT, previous_int_);
    std::signal(SIGTERM, previous_term_);
  }

 private:
  void (*previous_int_)(int);
  void (*previous_term_)(int);
};

/// Sets the OpenMP team size: --threads, else OMP_NUM_THREADS, else all cores. Set explicitly,
/// because a library called earlier in the process may have lowered it.
void use_threads(const RunOptions &options) {
#ifdef _OPENMP
  int threads = options.threads;
  if (threads <= 0) {
    const char *env = std::getenv("OMP_NUM_THREADS");
    threads = env && std::atoi(env) > 0 ? std::atoi(env) : omp_get_num_procs();
  }
  omp_set_num_threads(threads);
#else
  (void)options;
#endif
}

double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

/// Whether an event scheduled at `next` is due at time t; moves `next` to the first multiple of the
/// interval past t in one go (an interval far below Δt skips the multiples a step jumps over).
bool due(double t, double &next, double interval) {
  if (t < next - 1e-12) return false;
  next += interval;
  if (t >= next - 1e-12) next = (std::floor((t + 1e-12) / interval) + 1.0) * interval;
  return true;
}

class Run {
 public:
  Run(const Case &c, const RunOptions &options, std::ostream &out, std::ostream &err)
      : case_(c), options_(options), out_(out), err_(err), outputs_(c, options.output, state_), layout_(c) {}

  RunOutcome execute() {
    fs::create_directories(options_.output / "snapshots");
    // A run killed while writing (SIGKILL, a power cut) left its temporaries; this run owns the folder.
    for (const fs::path &d : {options_.output, options_.output / "snapshots"}) remove_stale_temporaries(d);
    ParticleSet<2> particles = initial_particles();
    IsphSolver<2> solver(case_, std::move(particles));
    start(solver);
    SignalGuard signals;
    const auto start_time = Clock::now();
    auto last_progress = start_time;
    const long first_step = solver.step();
    while (solver.time() < case_.isph.end_time - 1e-12 * case_.isph.end_time) {
      wall_seconds_now_ = seconds_since(start_time);
      if (pending_signal) return interrupt(solver);
      StepReport report;
      try {
        report = solver.advance();
      } catch (const StepFailure &f) {
        wall_seconds_now_ = seconds_since(start_time);
        return fail(solver, f);
      }
      account(solver, report);
      wall_seconds_now_ = seconds_since(start_time);
      if (write_due_outputs(solver)) return finish(solver, "steady");
      if (options_.progress_seconds > 0 && seconds_since(last_progress) >= options_.progress_seconds) {
        print_progress(solver, report, (solver.step() - first_step) / seconds_since(start_time));
        last_progress = Clock::now();
      }
    }
    wall_seconds_now_ = seconds_since(start_time);
    return finish(solver, "completed");
  }

 private:
  /// From the case's layout, or from the checkpoint to restart from (which must be this case's).
  ParticleSet<2> initial_particles() {
    if (!options_.restart && case_.isph.initial_state == InitialState::seepage) {
      const auto t0 = Clock::now();
      SeepageStart start = make_seepage_start(case_, nullptr);
      out_ << "initial state: the FE seepage state (H1 = " << start.upstream_level << " m, "
           << start.particles.count(ParticleKind::fluid) << " fluid particles, " << seconds_since(t0) << " s)\n";
      return std::move(start.particles);
    }
    if (!options_.restart) return make_initial_particles(case_, make_particle_layout(case_));
    state_ = read_checkpoint(*options_.restart);
    if (!state_.probe_rows.empty() && state_.probe_rows.front().size() != probe_columns(case_).size())
      case_.fail("probes", "the checkpoint " + options_.restart->string() + " has " +
                               std::to_string(state_.probe_rows.front().size()) + " probe columns, this case " +
                               std::to_string(probe_columns(case_).size()) + "; restart with the probes it was run with");
    if (state_.case_name != case_.name)
      case_.fail("name", "the checkpoint " + options_.restart->string() + " belongs to case '" + state_.case_name +
                             "', not to '" + case_.name + "'");
    if (const auto d = first_difference(state_.case_identity, case_.restart_identity)) {
      std::string free;
      for (const std::string &k : restart_free_keys()) free += (free.empty() ? "" : ", ") + k + (k.back() == '.' ? "*" : "");
      case_.fail(d->key, "the checkpoint " + options_.restart->string() + " was written with " + d->key + " = " +
                             (d->checkpoint_value.empty() ? "(not set)" : d->checkpoint_value) + ", this case has " +
                             (d->case_value.empty() ? "(not set)" : d->case_value) +
                             "; a restart continues the same case (only " + free + " may change)");
    }
    require_consistent_with_case(*options_.restart, state_, static_cast<int>(case_.materials.size()), case_.domain);
    return std::move(state_.particles);
  }

  void start(IsphSolver<2> &solver) {
    if (options_.restart) {
      solver.restore({state_.time, state_.step, state_.linear_solver, {state_.fluid_entered, state_.fluid_left},
                      state_.next_id, state_.resorted_at_step});
    } else {
      // After the solver's first evaluation of φ: Σ φ_i V_i = N V_0 from here on (formulation §5.4).
      state_.initial_fluid_volume = fluid_volume(solver.particles());
      outputs_.record_probes(solver);
      outputs_.write_snapshot(solver);
      state_.next_probe = case_.isph.probe_interval;
      state_.next_output = case_.isph.output_interval;
      state_.next_checkpoint = case_.isph.checkpoint_interval;
    }
    state_.particles = ParticleSet<2>();  // the solver owns the particles from here on
    print_header(solver);
  }

  /// Returns true when the run is steady and should stop. The detector runs on a new probe record
  /// before a checkpoint is written, so a checkpoint holds its verdict on every record it holds.
  bool write_due_outputs(const IsphSolver<2> &solver) {
    bool stop = false;
    if (due(solver.time(), state_.next_probe, case_.isph.probe_interval)) {
      outputs_.record_probes(solver);
      stop = detect_steady_state(solver);
    }
    if (due(solver.time(), state_.next_output, case_.isph.output_interval)) {
      outputs_.write_snapshot(solver);
      outputs_.write_growing_files();
    }
    if (due(solver.time(), state_.next_checkpoint, case_.isph.checkpoint_interval))
      outputs_.write_checkpoint(solver, wall_seconds());
    return stop;
  }

  /// Records the first steady probe record of a run with an inflow; true if the run should stop.
  bool detect_steady_state(const IsphSolver<2> &solver) {
    if (!case_.boundaries.inflow || state_.steady_time >= 0.0) return false;
    const SteadyStateSettings &settings = case_.isph.steady_state;
    if (!is_steady(state_.probe_rows, layout_, settings, case_.boundaries.inflow->unit_discharge)) return false;
    state_.steady_time = solver.time();
    out_ << "steady at t = " << solver.time() << " s: every probe's " << settings.window
         << " s running mean within " << settings.tolerance << " m of the previous window, Q_out within "
         << 100 * settings.discharge_tolerance << " % of q" << (settings.stop ? "; stopping" : "") << std::endl;
    return settings.stop;
  }

  RunOutcome interrupt(const IsphSolver<2> &solver) {
    outputs_.write_checkpoint(solver, wall_seconds());
    outputs_.write_growing_files();
    outputs_.write_summary(solver, "interrupted", "", wall_seconds());
    out_ << "\ninterrupted by signal " << pending_signal << " at t = " << solver.time()
         << " s: checkpoint written to " << (options_.output / "checkpoint.h5").string() << "\n";
    return RunOutcome::interrupted;
  }

  RunOutcome fail(const IsphSolver<2> &solver, const StepFailure &f) {
    std::ostringstream diagnosis;
    diagnosis << "isph: run stopped at step " << f.step << ", t = " << f.time << " s";
    if (f.particle != StepFailure::no_particle) diagnosis << ": particle " << f.particle;
    diagnosis << ": " << f.what();
    write_particle_snapshot(options_.output / "failure.h5", solver.particles(), {f.time, f.step, case_.name});
    outputs_.write_growing_files();
    outputs_.write_summary(solver, "failed", diagnosis.str(), wall_seconds());
    const fs::path checkpoint = options_.output / "checkpoint.h5";
    const std::string last_good = fs::exists(checkpoint) ? checkpoint.string() : options_.restart ? options_.restart->string() : "none";
    err_ << diagnosis.str() << "; last good checkpoint: " << last_good
         << ", failed state: " << (options_.output / "failure.h5").string() << "\n";
    return RunOutcome::failed;
  }

  RunOutcome finish(const IsphSolver<2> &solver, const std::string &status) {
    if (state_.snapshots.empty() || state_.snapshots.back().time < solver.time()) outputs_.write_snapshot(solver);
    outputs_.write_growing_files();
    outputs_.write_checkpoint(solver, wall_seconds());
    outputs_.write_summary(solver, status, "", wall_seconds());
    out_ << "done" << (status == "steady" ? " (steady)" : "") << ": t = " << solver.time() << " s in " << solver.step() << " steps, " << format_duration(wall_seconds())
         << " wall time; results in " << options_.output.string() << "\n";
    return RunOutcome::completed;
  }

  double wall_seconds() const { return state_.wall_seconds + wall_seconds_now_; }

  void print_header(const IsphSolver<2> &solver) {
    out_ << "isph run " << case_.name << ": " << solver.particles().count(ParticleKind::fluid) << " fluid of "
         << solver.particles().size() << " particles, h = " << solver.smoothing_length() << " m, " << thread_count()
         << " thread(s), to t = " << case_.isph.end_time << " s"
         << (options_.restart ? " (restarted at t = " + std::to_string(solver.time()) + " s)" : "") << "\n";
    const auto &table = solver.skeleton_table_accuracy();
    if (table.nodes > 0)
      out_ << "skeleton table: spacing " << table.spacing << " m, " << table.nodes << " nodes ("
           << std::setprecision(3) << static_cast<double>(table.bytes) / 1048576.0 << " MiB), |Δφ| ≤ "
           << table.max_phi_error << " against the direct sums at " << table.samples << " points\n"
           << std::setprecision(6);
  }

  void print_progress(const IsphSolver<2> &solver, const StepReport &report, double steps_per_second) {
    const double remaining =
        (case_.isph.end_time - solver.time()) / std::max(report.dt, 1e-300) / std::max(steps_per_second, 1e-300);
    out_ << "t = " << std::setprecision(4) << solver.time() << " / " << case_.isph.end_time << " s | step "
         << solver.step() << " | dt " << std::setprecision(3) << report.dt << " s | " << std::setprecision(4)
         << steps_per_second << " steps/s | PPE " << report.ppe.iterations << " it | ETA " << format_duration(remaining)
         << std::endl;
  }

  void account(const IsphSolver<2> &solver, const StepReport &report) {
    state_.ppe_iterations_total += report.ppe.iterations;
    state_.ppe_iterations_max = std::max<long>(state_.ppe_iterations_max, report.ppe.iterations);
    state_.statistics_steps += 1;
    state_.max_divergence_error = std::max(state_.max_divergence_error, report.max_divergence_error);
    state_.fluid_particle_steps += static_cast<double>(solver.particles().count(ParticleKind::fluid));
    state_.particle_steps += static_cast<double>(solver.particles().size());
    state_.stages.add(report);
  }

  const Case &case_;
  const RunOptions &options_;
  std::ostream &out_;
  std::ostream &err_;
  RunCheckpoint state_;  ///< everything of the run driver a checkpoint holds
  RunOutputs outputs_;
  ProbeLayout layout_;
  double wall_seconds_now_ = 0.0;
};

}  // namespace

RunOutcome run_simulation(const Case &c, const RunOptions &options, std::ostream &out, std::ostream &err) {
  use_threads(options);
  return Run(c, options, out, err).execute();
}

}  // namespace isph
