// The time loop (METHOD.md section 6): rates from neighbours, approximation, boundary treatments
// and stabilizers; integrator step; stability monitor; postprocessors; frames and run_summary.
#include <omp.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cspm/atomic_file.hpp>
#include <cspm/errors.hpp>
#include <cspm/execution.hpp>
#include <cspm/simulation.hpp>
#include <cspm/version.hpp>
#include <cspm/wall_contact.hpp>
#include <cspm_internal/loader.hpp>
#include <cspm_internal/particle_arrays.hpp>
#include <cspm_internal/vtk_output.hpp>
#include <cstdlib>
#include <filesystem>
#include <optional>

#include "checkpoint.hpp"
#include "crash_report.hpp"
#include "interrupt.hpp"
#include "mirror_ghosts.hpp"
#include "model.hpp"
#include "monitor.hpp"
#include "progress.hpp"
#include "run_folder.hpp"
#include "run_log.hpp"
#include "run_summary.hpp"
#include "symmetry.hpp"
#include "wall_sections.hpp"
#ifdef CSPM_MPI
#include "mpi/domain.hpp"
#include "mpi/session.hpp"
#endif

namespace cspm {

namespace fs = std::filesystem;

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

/// Whether this process writes the run's folder: the one process, or rank 0 of several.
bool mpi_root() {
#ifdef CSPM_MPI
  return mpi::rank() == 0;
#else
  return true;
#endif
}

/// Accumulates wall time per phase.
class PhaseTimer {
 public:
  void add(const std::string& phase, Clock::time_point since) { t_[phase] += seconds_since(since); }
  const std::map<std::string, double>& totals() const { return t_; }

 private:
  std::map<std::string, double> t_;
};

template <int Dim>
class Simulation {
 public:
  Simulation(const Deck& deck, const RunOptions& opts)
      : deck_(deck), opts_(opts), model_(Model<Dim>::build(deck)), s_(model_.settings) {
    SceneContext<Dim> ctx{model_.eos.get(), s_.h_factor};
    setup_ = model_.scene->build(ctx);
    wall_treatments_ = apply_wall_sections(deck_, setup_.walls, model_.boundary_names);
    ps_ = std::move(setup_.particles);
    // The particles' identities: their order in the scene, kept by every copy and output; given
    // before the symmetry cut, so that a kept particle has the id it has in a full run.
    ps_.id = Ids::LinSpaced(ps_.size(), 0, std::int64_t(ps_.size()) - 1);
    symmetry_ = cut_to_symmetry(deck_, ps_, setup_.walls, wall_treatments_);
    check_gas_in_front(deck_, ps_, setup_.walls);
    if (!symmetry_.planes.empty()) {
      // A symmetry plane is its ghosts: they are made even where the walls have none.
      if (!s_.mirror_ghosts)
        for (auto& w : setup_.walls) w.mirror_ghosts = w.mirror_ghosts && w.symmetry;
      spdlog::info("symmetry planes: {} of the scene's {} particles kept (1/{})", ps_.n_owned,
                   symmetry_.scene_particles, symmetry_.copies());
    }
    ghosts_ = s_.mirror_ghosts || !symmetry_.planes.empty();
    treatment_walls_.resize(model_.boundaries.size());
    make_treatment_walls();
    for (std::size_t k = 0; k < model_.boundaries.size(); ++k) {  // asked once (boundary.hpp)
      contact_reach_.push_back(model_.boundaries[k]->contact_reach());
      contact_events_.push_back(model_.boundaries[k]->contact_events());
      if (contact_events_.back().size() > BoundaryTreatment<Dim>::kContactEvents)
        throw PluginError("boundary treatment '" + model_.boundary_names[k] + "' names " +
                          std::to_string(contact_events_.back().size()) +
                          " contact events; at most " +
                          std::to_string(BoundaryTreatment<Dim>::kContactEvents));
    }
    contact_counts_.resize(model_.boundaries.size());
    h0_ = ps_.h;
    rho0_ = ps_.rho;
    ctx_.walls = &setup_.walls;
    ctx_.discontinuities = &setup_.discontinuities;
    ctx_.kernel = model_.kernel.get();
    rate_search_.emplace(ghosts_, *model_.search, *model_.kernel, s_.neighbour_skin, setup_.walls);
    for (const auto& st : model_.stabilizers)
      if (const auto req = st->step_neighbours())  // asked once (stabilizer.hpp)
        own_sets_.push_back(
            {st.get(), *req,
             std::make_unique<WallNeighbours<Dim>>(ghosts_, *model_.search, *model_.kernel,
                                                   s_.neighbour_skin, setup_.walls)});
    close(ps_);
    if (!model_.postprocessors_listed)
      model_.postprocessors = Model<Dim>::make_postprocessors(
          deck_, setup_.postprocessors,
          deck_.where("scene", "type") + " (its default [postprocessors] list)", &model_.resolved);
  }

  /// Who asked for the run and when (summary.json's run); run() adds the threads and the deck.
  RunInfo info;

  Index particles() const { return ps_.n_owned; }

  /// The steps to t_end at the initial time step (exact for a fixed dt); more than max_steps is
  /// an error before the run, not a run that stops after hours.
  double estimated_steps() const {
    const double steps = std::ceil(s_.t_end / time_step() * (1 - 1e-12));
    if (steps > double(s_.max_steps))
      throw InputError(deck_.where("simulation", s_.dt ? "dt" : "cfl") + ": about " +
                       fmt::format("{:.3g}", steps) +
                       " steps to t_end = " + fmt::format("{:g}", s_.t_end) +
                       " at the initial time step " + fmt::format("{:.3g}", time_step()) +
                       ", more than max_steps = " + std::to_string(s_.max_steps) +
                       "; expected a larger [simulation] max_steps, cfl or particle spacing");
    return steps;
  }
  /// Every wall with its geometry, motion and treatments (for cspm check).
  std::string walls_text() const {
    std::string s = describe_walls(setup_.walls, wall_treatments_, ghosts_);
    if (symmetry_.planes.empty()) return s;
    s += "symmetry: " + std::to_string(ps_.n_owned) + " of the scene's " +
         std::to_string(symmetry_.scene_particles) + " particles kept (1/" +
         std::to_string(symmetry_.copies()) + ")";
    for (std::size_t k = 0; k < symmetry_.dropped_walls.size(); ++k)
      s += (k ? " " : "; walls wholly behind a plane, dropped: ") + symmetry_.dropped_walls[k];
    return s + "\n";
  }

  /// The rates of every owned particle at the state ps (neighbours, approximation, boundaries,
  /// stabilizers). The ghosts go into ps itself, until the step ends: no copy of the owned
  /// particles next to them per evaluation; between plugin calls, so no plugin sees them move.
  void rates(Particles<Dim>& ps, Rates<Dim>& out) {
    auto t0 = Clock::now();
#ifdef CSPM_MPI
    if (domain_ && !fresh_) refresh_halo();  // the owners' state at this stage
    fresh_ = false;
#endif
    rate_search_->candidates(ps, ctx_.t, 1.0);
    timer_.add("neighbours", t0);
    t0 = Clock::now();
    rate_search_->pairs(PairData::gradients, nb_);  // the cutoff test and the kernel per pair
    timer_.add("pairs", t0);
    t0 = Clock::now();
    internal::size_for_overwrite(out, ps.n_owned);  // every value is written before it is read
    const Neighbours<Dim> nb = nb_.view();
    model_.approximation->gradients(ps, nb, out);
    timer_.add("approximation", t0);
    t0 = Clock::now();
    for (std::size_t k = 0; k < model_.boundaries.size(); ++k)
      model_.boundaries[k]->modify_gradients(ps, nb, out, treatment_ctx(k));
    // Eq. 1-3 from the gradients. Through restrict pointers: the arrays cannot alias, and
    // the compiler may then vectorise the divisions (else they stay scalar).
    for_each_range(ps.n_owned, [&](Index b, Index e) {
      const Mat<Dim>* gv = out.grad_v.data();
      const double *gp = out.grad_p.data(), *rho = ps.rho.data(), *p = ps.p.data();
      double* __restrict div_v = out.div_v.data(), * __restrict drho = out.drho.data();
      double* __restrict du = out.du.data(), * __restrict dv = out.dv.data();
#pragma omp simd
      for (Index i = b; i < e; ++i) {
        const double div = gv[i].trace();
        div_v[i] = div;
        drho[i] = -rho[i] * div;
        du[i] = -p[i] / rho[i] * div;
        for (int d = 0; d < Dim; ++d) dv[Dim * i + d] = -gp[Dim * i + d] / rho[i];
      }
    });
    for (auto& st : model_.stabilizers) st->add_rates(ps, nb, out, ctx_);
    timer_.add("rates", t0);
    ++rate_evaluations_;
    pair_entries_ += double(nb_.entries());
  }

  /// Closes the state after rho and u changed: p and c from the EOS, h from the density.
  void close(Particles<Dim>& ps) {
    for_each_range(ps.n_owned, [&](Index b, Index e) { close(ps, b, e); });
  }
  // The EOS and h in one pass over the range, while its particles are in the caches.
  void close(Particles<Dim>& ps, Index b, Index e) {
    model_.eos->update(ps, b, e);
    if (s_.variable_h)
      for (Index i = b; i < e; ++i) {
        const double ratio = rho0_[i] / ps.rho[i];  // h = h0 ratio^(1/Dim)
        ps.h[i] = h0_[i] * (Dim == 1 ? ratio : Dim == 2 ? std::sqrt(ratio) : std::cbrt(ratio));
      }
  }

  double time_step() const {
    if (s_.dt) return *s_.dt;
    // h_i / (c_i + |v_i|) for a block at a time, in a loop that vectorises (the division and
    // the square root were scalar in the chain of minima), then their minimum in order.
    const auto smallest = [&](Index b, Index e) {
      constexpr Index kBlock = 256;
      double dt = INFINITY, q[kBlock];
      const double *h = ps_.h.data(), *c = ps_.c.data(), *v = ps_.v.data();
      for (Index k0 = b; k0 < e; k0 += kBlock) {
        const Index len = std::min(kBlock, e - k0);
        for (Index k = 0; k < len; ++k) {
          const Index i = k0 + k;
          double v2 = 0;
          for (int d = 0; d < Dim; ++d) v2 += v[Dim * i + d] * v[Dim * i + d];
          q[k] = h[i] / (c[i] + std::sqrt(v2));
        }
        for (Index k = 0; k < len; ++k) dt = std::min(dt, q[k]);
      }
      return dt;
    };
    const double dt = *s_.cfl * reduce(ps_.n_owned, double(INFINITY), smallest,
                                       [](double a, double b) { return std::min(a, b); });
#ifdef CSPM_MPI
    if (domain_) return mpi::min(dt);  // a minimum: the same on any cut
#endif
    return dt;
  }

  RunResult run() {
    const auto start = Clock::now();
    RunResult res;
    res.output_dir = !opts_.restart.empty()     ? opts_.restart
                     : opts_.output_dir.empty() ? s_.output_dir
                                                : opts_.output_dir;
    std::unique_ptr<VtkOutput<Dim>> vtk;
    if (opts_.write_output && s_.frames)
      vtk = std::make_unique<VtkOutput<Dim>>(res.output_dir, parse_vtk_encoding(s_.encoding),
                                             s_.fields);
#ifdef CSPM_MPI
    if (vtk && mpi::launched()) vtk->set_piece(mpi::rank(), mpi::size());
#endif
    // The default thread count before anything runs in parallel (the stabilizers' set-up
    // included); run_deck set an explicit one before the scene.
    if (opts_.threads <= 0 && !std::getenv("OMP_NUM_THREADS"))
      omp_set_num_threads(default_threads());
    info.threads = omp_get_max_threads();
    info.deck = model_.resolved;
    for (auto& st : model_.stabilizers) st->initialize(ps_, ctx_);
    rho0_ = ps_.rho;  // h follows the density from the (possibly smoothed) initial state
    close(ps_);
    (void)estimated_steps();
    const Totals<Dim> initial = totals(ps_);
    const StabilityMonitor<Dim> monitor(ps_, s_.max_speed_factor);
    const Scalars p_initial = ps_.p;
    const PostprocessContext<Dim> pp_ctx{ps_,         setup_.walls,   setup_,
                                         *model_.eos, s_.t_end,       s_.output_times,
                                         s_.window,   res.output_dir, *model_.kernel};
    if (root_)  // on several ranks, rank 0's postprocessors see the gathered state
      for (auto& pp : model_.postprocessors) pp->initialize(pp_ctx);
    if (auto bad = monitor.check(ps_, ps_, setup_.walls, 0.0, 0.0))
      throw InputError(deck_.path() + ": the initial state is invalid: " + bad->reason +
                       " at particle " + std::to_string(bad->particle));
    const bool restarted = !opts_.restart.empty();
    auto write_frame = [&](double t) {
      const auto t0 = Clock::now();
      if (vtk) {
#ifdef CSPM_MPI
        if (domain_) {  // this rank's piece; a piece that cannot be written fails every rank
          domain_->owned(ps_, gathered_);
          std::string failed;
          try {
            vtk->write_frame(shown(gathered_), t);
          } catch (const OutputError& e) {
            failed = e.what();
          }
          failed = first_of_ranks(failed);
          if (!failed.empty()) throw OutputError(failed);
        } else
#endif
          vtk->write_frame(shown(ps_), t);
        const auto box = frame_box(t);  // a collective on several ranks
        if (!setup_.walls.empty() && root_) vtk->write_walls(setup_.walls, wall_treatments_, box);
      }
      last_frame_time_ = t;
      timer_.add("output", t0);
    };
    auto t0 = Clock::now();

    double t = 0;
    long step = 0;
    std::size_t next_out = 0;
    Progress progress(s_.t_end, opts_.progress && root_);
    Particles<Dim> last_good;
    std::optional<Instability<Dim>> instability;
    struct Stop {
      std::string status;
      int exit_code;
      std::string message;
    };
    std::optional<Stop> stop;  // interrupted, or max_steps reached: a result, not an error
    double dt = 0;
    // Checkpoints: every checkpoint_interval of simulated time, every checkpoint_wall_minutes,
    // and on an interrupt; each holds the state at the end of a step (the top of the loop).
    double next_checkpoint = s_.checkpoint_interval ? *s_.checkpoint_interval : INFINITY;
    const double wall_every =
        s_.checkpoint_wall_minutes ? 60 * *s_.checkpoint_wall_minutes : INFINITY;
    auto last_checkpoint = Clock::now();
    const auto state = [&](StateArchive& a) {
      a.value("t", t);
      a.value("step", step);
      a.value("next_out", next_out);
      a.value("next_checkpoint", next_checkpoint);
      this->state(a);
      if (vtk) vtk->state(a);
    };
    const auto checkpoint = [&] {
      if (!opts_.write_output) return;
      const auto t0 = Clock::now();
      StateArchive a;
      CheckpointHeader h{CSPM_VERSION,
                         fs::absolute(deck_.path()).string(),
                         model_.resolved.dump(),
                         deck_hash(model_.resolved.dump()),
                         Dim,
                         step,
                         t,
                         deck_.overrides()};
      h.state(a);
      state(a);  // on several ranks, every rank's particles in rank 0's archive
      if (root_) write_checkpoint(res.output_dir, a);
      last_checkpoint = Clock::now();
      spdlog::info("checkpoint at step {} (t = {:.6g}): {}, {:.3g} MB in {:.3f} s", step, t,
                   (fs::path(res.output_dir) / kCheckpointFile).string(), a.bytes().size() / 1e6,
                   seconds_since(t0));
      timer_.add("checkpoint", t0);
    };
    if (restarted) {
      CheckpointHeader h;
      StateArchive a = read_checkpoint(opts_.restart, h);
      check_checkpoint(a, h, model_.resolved.dump(), Dim);
      state(a);
      if (!a.at_end())
        throw InputError(a.where() + ": more state than this run has (another build wrote it)");
      if (!s_.checkpoint_interval) next_checkpoint = INFINITY;
      const std::string cleared =
          root_ ? clear_for_restart(res.output_dir, vtk ? vtk->frames() : 0) : "";
      if (!cleared.empty()) spdlog::info("{}: removed {}", res.output_dir, cleared);
      spdlog::info("restarted from {} at step {} (t = {:.6g})", a.where(), step, t);
    }
#ifdef CSPM_MPI
    if (mpi::launched() && mpi::size() > 1) distribute();
#endif
    spdlog::info("running {} particles in {}D to t = {} ({} threads{})",
                 std::int64_t(sum_of_ranks(double(owned_count()))), Dim, s_.t_end,
                 omp_get_max_threads(), distributed() ? " per rank" : "");
    try {
      if (!restarted) {
        write_frame(0.0);
        advance_walls(0.0);  // the gas's push from the start
      }
      while (next_out < s_.output_times.size()) {
        CrashReport::at_step(step);
        if (const int sig = any_rank(interrupt_signal())) {
          checkpoint();  // before the closing frame and the postprocessors' finish
          stop = Stop{
              "interrupted", kExitInterrupted,
              std::string(sig == SIGINT ? "SIGINT" : "SIGTERM") + " received after step " +
                  std::to_string(step) + " (t = " + fmt::format("{:.6g}", t) + ")" +
                  (opts_.write_output ? "; checkpoint written, `" + resume_command(res.output_dir) +
                                            "` continues the run"
                                      : "")};
          break;
        }
        if (step >= s_.max_steps) {
          stop = Stop{"max_steps", kExitMaxSteps,
                      deck_.where("simulation", "max_steps") +
                          ": max_steps = " + std::to_string(s_.max_steps) +
                          " reached at t = " + fmt::format("{:.6g}", t) +
                          " of t_end = " + fmt::format("{:.6g}", s_.t_end)};
          break;
        }
        const double target = s_.output_times[next_out];
        dt = time_step();
        if (!(dt > 0) || !std::isfinite(dt)) {
          instability = Instability<Dim>{"time step " + std::to_string(dt) + " is not positive"};
          break;
        }
        const bool hits = target - t <= dt * (1 + 1e-9);
        if (hits) dt = target - t;
        dt_min_ = std::min(dt_min_, dt);
        dt_max_ = std::max(dt_max_, dt);
        ctx_.t = t;
        ctx_.dt = dt;
        internal::copy_particles(ps_, last_good);
        t0 = Clock::now();
        for_each_particle(ps_.n_owned, [&](Index i) { ps_.flags[i] &= ~kFlagBoundary; });
        try {
          take_step(
              *model_.integrator, ps_, dt, rates_,
              [&](Particles<Dim>& ps, Rates<Dim>& out) { on_every_rank([&] { rates(ps, out); }); },
              [&](Particles<Dim>& ps, Index b, Index e) { close(ps, b, e); });
          internal::resize_ghosts(ps_, 0);  // the rates' ghosts
          timer_.add("integrate", t0);
          // Stabilizers first, so the wall conditions have the last word. One may have changed
          // rho or u (density_summation): the state is closed again (the same bits if none
          // did). Their neighbour searches may find the step's state broken too.
          t0 = Clock::now();
          for (auto& st : model_.stabilizers) on_every_rank([&] { after_step(*st); });
          if (!model_.stabilizers.empty()) close(ps_);
          timer_.add("smoothing", t0);
          t0 = Clock::now();
          for (std::size_t k = 0; k < model_.boundaries.size(); ++k)
            on_every_rank([&] { after_step(k); });
          // A treatment may have changed u of a particle it acted on (and flagged).
          for_each_particle(ps_.n_owned, [&](Index i) {
            if (ps_.flags[i] & kFlagBoundary) close(ps_, i, i + 1);
          });
          timer_.add("boundaries", t0);
        } catch (const NumericalBreakdown& e) {  // in one process
          ps_ = std::move(last_good);
          instability = Instability<Dim>{std::string(e.what()) + " in step " +
                                         std::to_string(step + 1) + " (t = " + std::to_string(t) +
                                         " -> " + std::to_string(t + dt) + ")"};
          break;
        }
#ifdef CSPM_MPI
        if (domain_) refresh_halo();  // the copies of the step's end: for the monitor and dt
#endif
        t = hits ? target : t + dt;
        ++step;
        t0 = Clock::now();
        instability = monitor.check(ps_, last_good, setup_.walls, t - dt, t);
#ifdef CSPM_MPI
        if (domain_) {
          if (broken_) instability = Instability<Dim>{*broken_};  // it came first
          instability = first_of_ranks(std::move(instability));
        }
#endif
        timer_.add("monitor", t0);
        if (instability) {
          ps_ = std::move(last_good);
          t -= dt;
          --step;
          instability->reason += " in step " + std::to_string(step + 1) +
                                 " (t = " + std::to_string(t) + " -> " + std::to_string(t + dt) +
                                 ")";
          break;
        }
        start_walls(p_initial, t);
#ifdef CSPM_MPI
        if (domain_ && !model_.postprocessors.empty()) {
          domain_->gather(ps_, gathered_);  // every step: a postprocessor may sum per step
          if (root_)
            for (auto& pp : model_.postprocessors)
              pp->observe(gathered_, setup_.walls, t, dt, hits);
        } else
#endif
          for (auto& pp : model_.postprocessors) pp->observe(ps_, setup_.walls, t, dt, hits);
        if (hits) {
          write_frame(t);
          ++next_out;
        }
        advance_walls(t);
#ifdef CSPM_MPI
        if (domain_ && domain_->due(ps_)) cut_again();
#endif
        progress.update(step, t, dt);
        if (next_out < s_.output_times.size() &&
            // The wall clock's say is rank 0's: every rank writes its part at the same step.
            (t >= next_checkpoint ||
             (std::isfinite(wall_every) &&
              any_rank(root_ && seconds_since(last_checkpoint) >= wall_every)))) {
          if (t >= next_checkpoint) {
            next_checkpoint += *s_.checkpoint_interval;
            if (next_checkpoint <= t) next_checkpoint = t + *s_.checkpoint_interval;
          }
          checkpoint();
        }
      }
    } catch (...) {
      // Whatever failed (a plugin may throw anything, an int too) is the run's error: the
      // summary says so; a file that could not be written is a result of its own (exit 5).
      bool output = false;
      res.message = "an exception that is no std::exception (thrown by a plugin?)";
      try {
        throw;
      } catch (const OutputError& e) {
        output = true;
        res.message = e.what();
      } catch (const std::exception& e) {
        res.message = e.what();
      } catch (...) {
      }
#ifdef CSPM_MPI
      // One rank's error: the others may wait for it in an exchange.
      if (domain_) mpi::abort(res.message, output ? kExitOutput : kExitInternal);
#endif
      progress.finish();
      res.status = "failed";
      res.exit_code = output ? kExitOutput : kExitInternal;
      finish(res, initial, t, step, start, nullptr, vtk.get());
      if (output) return res;
      throw;
    }
    progress.finish();
    if (stop) {
      res.status = stop->status;
      res.exit_code = stop->exit_code;
      res.message = stop->message;
      if (t > last_frame_time_) try_frame(write_frame, res, t);  // the state it stopped at
    } else if (instability) {
      res.status = "unstable";
      res.exit_code = kExitUnstable;
      res.message = instability->reason;
      if (t > last_frame_time_) try_frame(write_frame, res, t);  // the last good state
    } else {
      res.status = "completed";
      res.exit_code = kExitCompleted;
    }
    finish(res, initial, t, step, start, instability ? &*instability : nullptr, vtk.get());
    return res;
  }

 private:
  /// The state between steps besides the time and the frames, to or from a checkpoint (state.hpp):
  /// the particles, what the rates and the summary carry over, the neighbour lists (filtered in
  /// the same order after a restart), each plugin's and each wall's motion law's state.
  /// On several ranks (a collective) the particles of every rank are gathered into rank 0's
  /// archive, in id order, without the neighbour lists (a rank's are of its own particles): the
  /// run that loads it searches again, on any number of ranks. The lists change only the order
  /// of a row's sums, which the MPI build sorts (distributed.md): it continues bit for bit.
  void state(StateArchive& a) {
#ifdef CSPM_MPI
    if (domain_ && !a.loading()) {
      domain_->gather(ps_, gathered_, &h0_, &rho0_, &gathered_h0_, &gathered_rho0_);
      particles_state(a, gathered_, gathered_h0_, gathered_rho0_);
    } else
#endif
      particles_state(a, ps_, h0_, rho0_);
    a.value("rate_evaluations", rate_evaluations_);
    a.value("pair_entries", pair_entries_);
    a.value("dt_min", dt_min_);
    a.value("dt_max", dt_max_);
    a.value("last_frame_time", last_frame_time_);
    bool lists = !distributed();
    a.value("neighbour_lists", lists);
    if (lists) {
      rate_search_->state(a);
      for (auto& o : own_sets_) o.search->state(a);
    } else if (a.loading()) {
      rate_search_->invalidate();
      for (auto& o : own_sets_) o.search->invalidate();
    }
    const auto part = [&](const std::string& label, auto& plugin) {
      std::string found = label;
      a.value("plugin", found);
      if (found != label)
        throw InputError(a.where() + ": the state of " + found + " where this run has " + label);
      plugin.state(a);
    };
    part("approximation", *model_.approximation);
    part("integrator", *model_.integrator);
    for (std::size_t k = 0; k < model_.stabilizers.size(); ++k)
      part("stabilizer " + std::to_string(k), *model_.stabilizers[k]);
    for (std::size_t k = 0; k < model_.boundaries.size(); ++k) {
      part("boundary " + model_.boundary_names[k], *model_.boundaries[k]);
      for (double& n : contact_counts_[k].n) {  // every rank's, held by rank 0 after a load
        double all = a.loading() ? 0 : sum_of_ranks(n);
        a.value("contact_events", all);
        if (a.loading()) n = root_ ? all : 0;
      }
    }
    for (std::size_t k = 0; k < model_.postprocessors.size(); ++k)
      part("postprocessor " + std::to_string(k), *model_.postprocessors[k]);
    for (auto& w : setup_.walls)
      if (w.motion) part("motion of wall " + w.name, *w.motion);
  }

  static void particles_state(StateArchive& a, Particles<Dim>& ps, Scalars& h0, Scalars& rho0) {
    a.value("particles.n_owned", ps.n_owned);
    a.matrix("particles.x", ps.x);
    a.matrix("particles.v", ps.v);
    for (auto [name, s] : {std::pair{"m", &ps.m},
                           {"rho", &ps.rho},
                           {"u", &ps.u},
                           {"p", &ps.p},
                           {"c", &ps.c},
                           {"h", &ps.h}})
      a.matrix(std::string("particles.") + name, *s);
    a.matrix("particles.flags", ps.flags);
    a.matrix("particles.id", ps.id);
    std::size_t fields = ps.fields.size();
    a.value("particles.fields", fields);
    auto field = ps.fields.begin();
    for (std::size_t k = 0; k < fields; ++k) {
      std::string name = a.loading() ? "" : field->first;
      a.value("field.name", name);
      a.matrix("field." + name, a.loading() ? ps.fields[name] : (field++)->second);
    }
    a.matrix("h0", h0);
    a.matrix("rho0", rho0);
  }

  /// Walls waiting for the incident shock start moving at the end of the step in which a
  /// particle within 2h of them first exceeds their law's trigger ratio x its initial pressure.
  void start_walls(const Scalars& p_initial, double t) {
    for (auto& w : setup_.walls) {
      const double ratio = w.motion ? w.motion->shock_trigger() : 0.0;
      if (!(ratio > 0)) continue;
      bool arrived = false;
      for (Index i = 0; i < ps_.n_owned && !arrived; ++i)
        arrived = std::abs(w.distance(ps_.x.col(i), t)) < 2 * ps_.h[i] &&
                  ps_.p[i] > ratio * p_initial[initial_index(i)];
      if (!any_rank(arrived)) continue;
      w.motion->start(t);
      spdlog::info("wall '{}' starts moving at t = {:.6g} (shock arrived)", w.name, t);
    }
  }

  /// The walls the gas moves, moved on from t: each is shown the mean pressure on its faces.
  void advance_walls(double t) {
    for (const auto& w : setup_.walls) {
      if (!w.motion || !w.motion->coupled()) continue;
      find_wall_contacts(ps_, std::vector<Wall<Dim>>{w}, t, 1.0, load_contacts_);
      // (particle id, face, p) of each contact in particle order: every rank's, on several.
      load_.clear();
      for (const auto& c : load_contacts_) {
        if (c.distance < 0) continue;  // behind a one-sided wall: not gas it holds
        if (!is_owned(c.particle)) continue;
        load_.insert(load_.end(), {double(ps_.id[c.particle]), double(c.normal.dot(w.normal) < 0),
                                   ps_.p[c.particle]});
      }
#ifdef CSPM_MPI
      if (domain_) load_ = mpi::ordered_rows(load_, 3);
#endif
      double sum[2] = {0, 0};
      long n[2] = {0, 0};
      for (std::size_t k = 0; k < load_.size(); k += 3) {
        const int back = int(load_[k + 1]);
        sum[back] += load_[k + 2];
        ++n[back];
      }
      WallLoad<Dim> load;
      load.t = t;
      load.normal = w.normal;
      if (n[0]) load.p_front = sum[0] / double(n[0]);
      if (n[1]) load.p_back = sum[1] / double(n[1]);
      w.motion->advance(load);
    }
  }

  /// Each treatment's walls (the ones that name it), copied from the run's: a treatment's
  /// ctx.walls and the wall indices of its contacts refer to its own list.
  void make_treatment_walls() {
    for (std::size_t k = 0; k < model_.boundaries.size(); ++k) {
      treatment_walls_[k].clear();
      for (std::size_t w = 0; w < setup_.walls.size(); ++w) {
        const auto& names = wall_treatments_[w];
        if (std::find(names.begin(), names.end(), model_.boundary_names[k]) != names.end())
          treatment_walls_[k].push_back(setup_.walls[w]);
      }
    }
  }
  /// The step context of treatment k: the run's, with its own walls.
  StepContext<Dim> treatment_ctx(std::size_t k) const {
    StepContext<Dim> c = ctx_;
    c.walls = &treatment_walls_[k];
    return c;
  }

  /// Treatment k after a step: its bulk hook, then its per-contact hook on its contacts.
  void after_step(std::size_t k) {
    BoundaryTreatment<Dim>& b = *model_.boundaries[k];
    const StepContext<Dim> c = treatment_ctx(k);
    b.after_step(ps_, c);
    if (!(contact_reach_[k] > 0)) return;
    contact_counts_[k] =
        for_each_wall_contact(ps_, *c.walls, c.t + c.dt, contact_reach_[k], contact_counts_[k],
                              [&](const WallContact<Dim>& wc, EventCounts& n) {
                                const unsigned events = b.after_contact(ps_, wc, c);
                                if (owned(wc.particle))
                                  n.add(events);  // a halo copy's contact is its owner's
                              });
  }

  /// The particles the outputs show: the owned ones, or with [output] mirror_symmetry the full
  /// field (their mirror images through the symmetry planes too).
  const Particles<Dim>& shown(const Particles<Dim>& ps) {
    if (!s_.mirror_symmetry || symmetry_.planes.empty()) return ps;
    mirrored_field(ps, setup_.walls, std::int64_t(symmetry_.scene_particles), shown_);
    return shown_;
  }

  /// A stabilizer's after_step, with the neighbour set it asks for (its ghosts in ps_ for the
  /// call).
  void after_step(Stabilizer<Dim>& st) {
    const auto own = std::find_if(own_sets_.begin(), own_sets_.end(),
                                  [&](const OwnSet& o) { return o.stabilizer == &st; });
    if (own == own_sets_.end()) {
      st.after_step(ps_, Neighbours<Dim>{}, ctx_);
      return;
    }
#ifdef CSPM_MPI
    if (domain_) refresh_halo();  // its neighbours' values of the step's end
#endif
    own->search->build(ps_, ctx_.t + ctx_.dt, own->request.scale, own->request.what, own_nb_);
    st.after_step(ps_, own_nb_.view(), ctx_);
    internal::resize_ghosts(ps_, 0);
  }

  void finish(RunResult& res, const Totals<Dim>& initial, double t, long step,
              Clock::time_point start, const Instability<Dim>* bad, VtkOutput<Dim>* vtk) {
    res.t_final = t;
    res.steps = step;
    res.particles = long(ps_.n_owned);
    res.rate_evaluations = rate_evaluations_;
    res.pair_entries = pair_entries_;
#ifdef CSPM_MPI
    if (domain_) {  // rank 0 writes the run's files from every rank's particles, in id order
      domain_stats_ = {{"mpi_ranks", double(mpi::size())},
                       {"mpi_halo_fraction", domain_->halo_fraction()},
                       {"mpi_bytes_per_refresh", domain_->bytes_per_refresh()},
                       {"mpi_peers_max", double(domain_->peers())},
                       {"mpi_refreshes", double(domain_->refreshes())},
                       {"mpi_cuts", double(domain_->cuts())}};
      for (auto& counts : contact_counts_)
        for (double& n : counts.n) n = sum_of_ranks(n);
      domain_->gather(ps_, gathered_);
      if (!root_) return;
      ps_ = std::move(gathered_);
      res.particles = long(ps_.n_owned);
    }
#endif
    for (auto& pp : model_.postprocessors) {
      try {
        pp->finish(ps_, setup_.walls, t);
      } catch (const std::exception& e) {
        if (res.status != "failed") throw;
        // The run's own error is the one to report, not what a postprocessor made of its state.
        spdlog::warn("a postprocessor could not finish on the failed run's state: {}", e.what());
        continue;
      }
      res.errors.merge(pp->errors());
    }
    res.wall_seconds = seconds_since(start);
    res.phase_seconds = timer_.totals();
    if (!opts_.write_output) return;
    const auto t0 = Clock::now();
    // Each file on its own: one that cannot be written does not keep the others (the summary
    // above all) from being written; the run is then "failed" with the first such file named.
    const auto attempt = [&](const auto& write) {
      try {
        write();
      } catch (const OutputError& e) {
        fail_output(res, e.what());
      }
    };
    attempt([&] {
      write_text_atomically((fs::path(res.output_dir) / "final.csv").string(),
                            csv_text(shown(ps_)));
    });
    timer_.add("output", t0);
    res.wall_seconds = seconds_since(start);
    try {
      write_summary(res, initial, bad, vtk);
    } catch (const OutputError& e) {
      // No summary: the terminal is the only place left to say why.
      const std::string was = res.status + (res.message.empty() ? "" : ": " + res.message);
      fail_output(res, e.what());
      spdlog::error(
          "no summary.json: the run's status ({}) is in run.log and on this terminal only", was);
    }
  }

  /// A write failed: the run is "failed" (exit kExitOutput) with the first such failure named.
  static void fail_output(RunResult& res, const std::string& what) {
    spdlog::error("{}", what);
    if (res.exit_code == kExitOutput) return;  // the first failure is the one to report
    res.message = res.message.empty() || res.status == "completed"
                      ? what
                      : what + " (after: " + res.status + ", " + res.message + ")";
    res.status = "failed";
    res.exit_code = kExitOutput;
  }

  /// The closing frame of a run that stopped early; a write failure fails the run.
  template <class Write>
  static void try_frame(const Write& write_frame, RunResult& res, double t) {
    try {
      write_frame(t);
    } catch (const OutputError& e) {
      fail_output(res, e.what());
    }
  }

  /// The particles shown and the walls' points at time t, with a margin of the largest support:
  /// the box infinite walls are clipped to in the walls frame at t (the full field's when it is
  /// shown, after shown()).
  Eigen::AlignedBox<double, Dim> frame_box(double t) const {
    Eigen::AlignedBox<double, Dim> box;
    const bool full = s_.mirror_symmetry && !symmetry_.planes.empty();
    const Particles<Dim>& all = full ? shown_ : ps_;
    for (Index i = 0; i < all.n_owned; ++i) box.extend(Vec<Dim>(all.x.col(i)));
    for (const auto& w : setup_.walls) box.extend(Vec<Dim>(w.point + w.shift(t)));
    double margin = model_.kernel->support() * (ps_.n_owned ? ps_.h.maxCoeff() : 0.0);
#ifdef CSPM_MPI
    if (domain_) {  // every rank's particles
      margin = mpi::max(margin);
      const bool empty = box.isEmpty();
      for (int d = 0; d < Dim; ++d) {
        box.min()[d] = mpi::min(empty ? INFINITY : box.min()[d]);
        box.max()[d] = mpi::max(empty ? -INFINITY : box.max()[d]);
      }
    }
#endif
    box.min().array() -= margin;
    box.max().array() += margin;
    return box;
  }

  void write_summary(RunResult& res, const Totals<Dim>& initial, const Instability<Dim>* bad,
                     VtkOutput<Dim>* vtk) {
    std::map<std::string, double> stats = model_.approximation->statistics();
    for (const auto& st : model_.stabilizers) stats.merge(st->statistics());
    for (const auto& b : model_.boundaries) stats.merge(b->statistics());
    for (std::size_t k = 0; k < model_.boundaries.size(); ++k)
      for (std::size_t e = 0; e < contact_events_[k].size(); ++e)
        stats[model_.boundary_names[k] + "_" + contact_events_[k][e]] = contact_counts_[k].n[e];
    stats["neighbour_searches"] = double(rate_search_->verlet().builds());
    stats["neighbour_list_updates"] = double(rate_search_->verlet().updates());
    double own_builds = 0, own_updates = 0;
    for (const auto& o : own_sets_) {
      own_builds += double(o.search->verlet().builds());
      own_updates += double(o.search->verlet().updates());
    }
    stats["stabilizer_neighbour_searches"] = own_builds;
    stats["stabilizer_neighbour_list_updates"] = own_updates;
    stats.insert(domain_stats_.begin(), domain_stats_.end());
    const Totals<Dim> final_t = totals(ps_);
    std::vector<std::string> part_errors;  // the postprocessors' files that could not be written
    const SummaryInput<Dim> in{
        .result = res,
        .deck = deck_,
        .settings = s_,
        .plugins = model_.used,
        .statistics = stats,
        .walls = setup_.walls,
        .add_parts =
            [&](Json& summary) {
              if (!symmetry_.planes.empty()) summary.set("symmetry", symmetry_json());
              for (const auto& pp : model_.postprocessors) try {
                  pp->write(summary, res.output_dir);
                } catch (const OutputError& e) {
                  part_errors.push_back(e.what());
                }
            },
        .phase_seconds = timer_.totals(),
        .rate_evaluations = rate_evaluations_,
        .dt_min = dt_min_,
        .dt_max = dt_max_,
        .run = info,
        .frames = long(vtk ? vtk->frames() : 0),
        .initial = initial,
        .final_totals = final_t,
        .instability = bad,
    };
    std::string text = summary_json(in);
    if (!part_errors.empty()) {  // the summary says so: its status is that of the run as written
      fail_output(res, part_errors.front());
      part_errors.clear();
      text = summary_json(in);
    }
    write_text_atomically((fs::path(res.output_dir) / "summary.json").string(), text);
  }

  /// summary.json's "symmetry": the planes, and what the figures of the summary are of.
  Json symmetry_json() const {
    Json planes = Json::array(), dropped = Json::array();
    for (const auto& p : symmetry_.planes) planes.push(p);
    for (const auto& w : symmetry_.dropped_walls) dropped.push(w);
    Json j = Json::object();
    j.set("planes", planes);
    j.set("walls_behind", dropped);
    j.set("scene_particles", long(symmetry_.scene_particles));
    j.set("copies", long(symmetry_.copies()));
    j.set("outputs_mirrored", s_.mirror_symmetry);
    j.set("totals",
          "particles, conservation and every postprocessor's figures are of the kept part; the "
          "full field's mass, energy and momentum along each plane are copies x those");
    return j;
  }

  /// One thread per 5000 particles, at most one per core: on several ranks, of the rank's share
  /// and of its share of the node's cores.
  int default_threads() const {
    Index n = ps_.n_owned;
    int cores = omp_get_num_procs();
#ifdef CSPM_MPI
    n /= mpi::size();
    cores = std::max(1, cores / mpi::local_size());
#endif
    return int(std::clamp<Index>(n / 5000, 1, cores));
  }
  /// Particle i's index in the state the run started from.
  Index initial_index(Index i) const {
#ifdef CSPM_MPI
    if (domain_)  // its id among the ids the run started with (a symmetry cut leaves gaps)
      return Index(std::lower_bound(initial_ids_.begin(), initial_ids_.end(), ps_.id[i]) -
                   initial_ids_.begin());
#endif
    return i;
  }
  /// Whether this rank owns particle i (of the one process: every particle).
  bool is_owned([[maybe_unused]] Index i) const {
#ifdef CSPM_MPI
    if (domain_) return domain_->is_owned(i);
#endif
    return true;
  }

  /// The particles this process owns (on several ranks, not its halo's copies).
  Index owned_count() const {
#ifdef CSPM_MPI
    if (domain_) return domain_->owned_count();
#endif
    return ps_.n_owned;
  }
  /// Whether local particle i is this process's own (not a halo copy of another rank's).
  bool owned(Index i) const {
#ifdef CSPM_MPI
    if (domain_) return domain_->is_owned(i);
#endif
    (void)i;
    return true;
  }
  /// Whether this run is one of several ranks.
  bool distributed() const {
#ifdef CSPM_MPI
    return domain_ != nullptr;
#else
    return false;
#endif
  }
  /// v on this rank, or its largest on any rank (a signal received by one): the same everywhere.
  int any_rank(int v) const {
#ifdef CSPM_MPI
    if (domain_) return mpi::max(v);
#endif
    return v;
  }
  /// f(), and on several ranks a numerical breakdown in it kept for the step's end, where every
  /// rank stops with the lowest rank's (first_of_ranks): until then the rank takes the step's
  /// exchanges as the others do (the state it exchanges is thrown away), none is left waiting.
  template <class F>
  void on_every_rank(F&& f) {
#ifdef CSPM_MPI
    if (domain_) {
      try {
        f();
      } catch (const NumericalBreakdown& e) {
        if (!broken_) broken_ = e.what();
      }
      return;
    }
#endif
    f();
  }
  /// The command that continues this run from its checkpoint in dir.
  static std::string resume_command(const std::string& dir) {
#ifdef CSPM_MPI
    if (mpi::launched() && mpi::size() > 1)
      return "mpirun -np " + std::to_string(mpi::size()) + " cspm resume " + dir;
#endif
    return "cspm resume " + dir;
  }
  /// v summed over the ranks, on every rank (v in one process).
  double sum_of_ranks(double v) const {
#ifdef CSPM_MPI
    if (domain_) return mpi::sum(v);
#endif
    return v;
  }

#ifdef CSPM_MPI
  /// The particles cut between the ranks, at the start: each keeps its part and the halo.
  void distribute() {
    initial_ids_.assign(ps_.id.data(), ps_.id.data() + ps_.n_owned);  // every particle, in order
    // The halo's depth: the longest pair, the rates' or a stabilizer's own set's (scale x h).
    double scale = 1;
    for (const auto& o : own_sets_) scale = std::max(scale, o.request.scale);
    domain_ = std::make_unique<mpi::Domain<Dim>>(scale * model_.kernel->support(),
                                                 std::max(s_.neighbour_skin, 0.1));
    cut_again();
    spdlog::info(
        "{} ranks: rank 0 owns {} particles and holds copies of {} of the others' (its halo)",
        mpi::size(), domain_->owned_count(), ps_.n_owned - domain_->owned_count());
  }
  void cut_again() {
    domain_->cut(ps_, h0_, rho0_, domain_->cuts() == 0);
    rate_search_->invalidate();  // new points: searched again
    for (auto& o : own_sets_) o.search->invalidate();
    fresh_ = true;
  }
  void refresh_halo() {
    const auto t0 = Clock::now();
    domain_->refresh(ps_, h0_, rho0_);
    fresh_ = true;
    timer_.add("halo", t0);
  }
  /// The instability found on the lowest rank that found one, on every rank.
  /// The lowest rank that has one (size() if none).
  static int first_rank(bool has) {
    return -mpi::max(has ? -mpi::rank() : -mpi::size());
  }
  /// The instability found on the lowest rank that found one, on every rank, its particle as
  /// one process numbers it.
  std::optional<Instability<Dim>> first_of_ranks(std::optional<Instability<Dim>> bad) const {
    const int first = first_rank(bool(bad));
    if (first == mpi::size()) return std::nullopt;
    Instability<Dim> r = bad && mpi::rank() == first ? *bad : Instability<Dim>{};
    r.reason = mpi::broadcast(r.reason, first);
    double where[Dim + 1] = {r.particle >= 0 ? double(initial_index(r.particle)) : -1.0};
    for (int d = 0; d < Dim; ++d) where[1 + d] = r.position[d];
    mpi::broadcast(where, Dim + 1, first);
    r.particle = Index(where[0]);
    for (int d = 0; d < Dim; ++d) r.position[d] = where[1 + d];
    return r;
  }
  /// The lowest rank's message, on every rank ("" if no rank has one).
  static std::string first_of_ranks(const std::string& message) {
    const int first = first_rank(!message.empty());
    return first == mpi::size() ? "" : mpi::broadcast(message, first);
  }
  std::unique_ptr<mpi::Domain<Dim>> domain_;  // on several ranks: this rank's part
  bool fresh_ = false;                        // the halo holds its owners' values
  std::optional<std::string> broken_;         // this step's numerical breakdown, on this rank
  std::vector<std::int64_t> initial_ids_;     // every particle's id at the start, ascending
  Particles<Dim> gathered_;              // every rank's particles (rank 0), or this rank's piece
  Scalars gathered_h0_, gathered_rho0_;  // with a checkpoint's gathered_, theirs
#endif
  std::map<std::string, double> domain_stats_;  // summary.json's figures of the ranks
  const bool root_ = mpi_root();  // rank 0, or the one process: writes the run's files

  const Deck& deck_;
  RunOptions opts_;
  Model<Dim> model_;
  const Settings& s_;
  SceneSetup<Dim> setup_;
  SymmetryCut symmetry_;
  bool ghosts_ = false;  // mirror ghosts in the run: [simulation] mirror_ghosts or a plane's
  Particles<Dim> ps_;
  Particles<Dim> shown_;  // the full field, for the outputs (shown)
  Scalars h0_, rho0_;
  NeighbourStore<Dim> nb_;  // the rates' rows
  Rates<Dim> rates_;
  std::optional<WallNeighbours<Dim>> rate_search_;  // the rates' neighbours, ghosts and plates
  /// The same for each stabilizer that asks for a set of its own (one each: a Verlet list keeps
  /// one smoothing-length scale).
  struct OwnSet {
    const Stabilizer<Dim>* stabilizer;
    NeighbourRequest request;
    std::unique_ptr<WallNeighbours<Dim>> search;
  };
  std::vector<OwnSet> own_sets_;
  NeighbourStore<Dim> own_nb_;
  StepContext<Dim> ctx_;
  std::vector<std::vector<std::string>> wall_treatments_;  // per wall of setup_.walls
  std::vector<std::vector<Wall<Dim>>> treatment_walls_;    // per treatment
  std::vector<WallContact<Dim>> load_contacts_;            // advance_walls'
  std::vector<double> load_;                               // and its (id, face, p) rows
  /// Per treatment: its per-contact hook's reach and event names, and the events counted.
  struct EventCounts {
    double n[BoundaryTreatment<Dim>::kContactEvents] = {};
    void add(unsigned bits) {
      for (std::size_t e = 0; e < BoundaryTreatment<Dim>::kContactEvents; ++e)
        n[e] += bits >> e & 1;
    }
    EventCounts& operator+=(const EventCounts& o) {
      for (std::size_t e = 0; e < BoundaryTreatment<Dim>::kContactEvents; ++e) n[e] += o.n[e];
      return *this;
    }
  };
  std::vector<double> contact_reach_;
  std::vector<std::vector<std::string>> contact_events_;
  std::vector<EventCounts> contact_counts_;
  PhaseTimer timer_;
  long rate_evaluations_ = 0;
  double pair_entries_ = 0;
  double dt_min_ = INFINITY, dt_max_ = 0;
  double last_frame_time_ = 0;
};

template <class F>
auto dispatch(int dim, F&& f) {
  switch (dim) {
    case 1:
      return f(std::integral_constant<int, 1>{});
    case 2:
      return f(std::integral_constant<int, 2>{});
    case 3:
      return f(std::integral_constant<int, 3>{});
  }
  throw InputError("dimension must be 1, 2 or 3");
}

}  // namespace

void load_plugins(const Deck& deck) {
  const Params params = deck.params("plugins", plugins_params());
  const fs::path base = fs::path(deck.path()).parent_path();
  auto resolve = [&](const std::vector<std::string>& items) {
    std::vector<std::string> out;
    for (const auto& s : items) out.push_back(fs::path(s).is_absolute() ? s : (base / s).string());
    return out;
  };
  try {
    PluginLoader::instance().load_all(resolve(params.strings("paths")),
                                      resolve(params.strings("libraries")));
  } catch (const PluginError& e) {
    throw PluginError(deck.where("plugins") + ": " + e.what());
  }
}

std::string check_deck(const Deck& deck) {
  load_plugins(deck);
  const Settings s = read_settings(deck);
  return dispatch(s.dimension, [&](auto dim) {
    Simulation<decltype(dim)::value> sim(deck, RunOptions{});
    const double steps = sim.estimated_steps();
    return std::to_string(sim.particles()) + " particles in " + std::to_string(dim()) +
           "D, t_end = " + fmt::format("{:g}", s.t_end) + ", " + (s.dt ? "" : "about ") +
           (steps < 1e7 ? fmt::format("{:.0f}", steps) : fmt::format("{:.3g}", steps)) +
           " steps\n" + sim.walls_text();
  });
}

CheckpointedDeck checkpoint_deck(const std::string& dir) {
  CheckpointHeader h;
  (void)read_checkpoint(dir, h);
  return {h.deck, h.sets};
}

RunResult run_deck(const Deck& deck, const RunOptions& options) {
#ifdef CSPM_MPI
  // Several ranks: rank 0 alone keeps the folder, the log and the crash report, and says what the
  // deck's warnings are; the others log errors only (each rank its own).
  const bool ranks = mpi::launched() && mpi::size() > 1;
  if (ranks && mpi::rank() > 0) {
    spdlog::set_level(std::max(spdlog::get_level(), spdlog::level::err));
    if (!std::freopen("/dev/null", "w", stdout)) spdlog::error("rank {}: stdout kept", mpi::rank());
  }
#else
  // mpirun starting several copies of a build without MPI: each would run the whole deck alone.
  for (const char* var : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_SIZE"})
    if (const char* n = std::getenv(var); n && std::atoi(n) > 1)
      throw InputError("started by mpirun as one of " + std::string(n) +
                       " processes, but this cspm is built without MPI: run the build of "
                       "-DCSPM_MPI=ON (docs/user/running-on-mpi.md), or run it without mpirun");
#endif
  load_plugins(deck);
  const Settings s = read_settings(deck);
  if (options.threads > 0) omp_set_num_threads(options.threads);  // the scene's set-up too
  RunInfo info;
  info.command = options.command;
  info.date = iso8601_utc(std::chrono::system_clock::now());
  info.host = host_name();
  // The log starts before the model is built, so that its warnings are in it too.
  std::optional<RunFolder> folder;
  std::optional<RunLog> log;
  std::optional<CrashReport> crash;
  const InterruptGuard interrupts;  // SIGINT, SIGTERM: the loop ends the run as "interrupted"
  const bool restart = !options.restart.empty();
  const auto same = [](const std::string& a, const std::string& b) {
    return fs::weakly_canonical(fs::absolute(a)) == fs::weakly_canonical(fs::absolute(b));
  };
  if (restart && (!options.write_output ||
                  (!options.output_dir.empty() && !same(options.output_dir, options.restart))))
    throw InputError("a restarted run writes into the folder it continues (" + options.restart +
                     "), not into " + (options.write_output ? options.output_dir : "nothing"));
#ifdef CSPM_MPI
  // Rank 0 tells the others that the folder is ready, or that it could not make it.
  mpi::RootGate folder_ready(ranks);
#endif
  if (options.write_output && mpi_root()) {
    const std::string dir = restart                      ? options.restart
                            : options.output_dir.empty() ? s.output_dir
                                                         : options.output_dir;
    // Locked, and cleared before anything of this run is written (a restart clears only once
    // its checkpoint is checked, and keeps the frames and the run.log it continues).
    folder.emplace(dir, restart);
    log.emplace((fs::path(dir) / "run.log").string(), restart);
    crash.emplace(dir, deck.path());  // a crash still leaves a summary.json saying so
#ifdef CSPM_MPI
    const std::string mpi_text =
        ranks ? ", MPI on " + std::to_string(mpi::size()) + " ranks" : ", MPI";
#else
    const std::string mpi_text;
#endif
    log->note("cspm " CSPM_VERSION " (plugin ABI " + std::to_string(CSPM_PLUGIN_ABI_VERSION) +
              ", " CSPM_BUILD_FLAVOUR + mpi_text + ") on " + (info.host.empty() ? "?" : info.host) +
              ", " + info.date);
    if (!info.command.empty()) log->note("command: " + command_text(info.command));
    log->note("deck: " + deck.path());
    if (!folder->cleared().empty()) spdlog::info("{}: removed {}", dir, folder->cleared());
  }
#ifdef CSPM_MPI
  folder_ready.pass();
#endif
  try {
    RunResult res = dispatch(s.dimension, [&](auto dim) {
      Simulation<decltype(dim)::value> sim(deck, options);
      sim.info = info;
      return sim.run();
    });
    if (log)
      log->note(fmt::format("status: {}{}, {} steps, t = {}, wall time {:.3f} s", res.status,
                            res.message.empty() ? "" : " (" + res.message + ")", res.steps,
                            res.t_final, res.wall_seconds));
    return res;
  } catch (const std::exception& e) {
    if (log) log->note(std::string("error: ") + e.what());
    throw;
  }
}

}  // namespace cspm
