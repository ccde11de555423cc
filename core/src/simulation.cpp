// The time loop (METHOD.md section 6): rates from neighbours, approximation, boundary treatments
// and stabilizers; integrator step; stability monitor; postprocessors; frames and run_summary.
#include <omp.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cmath>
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

#include "mirror_ghosts.hpp"
#include "model.hpp"
#include "monitor.hpp"
#include "progress.hpp"
#include "run_log.hpp"
#include "run_summary.hpp"
#include "wall_sections.hpp"

namespace cspm {

namespace fs = std::filesystem;

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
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
    treatment_walls_.resize(model_.boundaries.size());
    refresh_treatment_walls();
    ps_ = std::move(setup_.particles);
    // The particles' identities: their order in the scene, kept by every copy and output.
    ps_.id = Ids::LinSpaced(ps_.size(), 0, std::int64_t(ps_.size()) - 1);
    h0_ = ps_.h;
    rho0_ = ps_.rho;
    ctx_.walls = &setup_.walls;
    ctx_.discontinuities = &setup_.discontinuities;
    ctx_.kernel = model_.kernel.get();
    rate_search_.emplace(s_.mirror_ghosts, *model_.search, *model_.kernel, s_.neighbour_skin,
                         setup_.walls);
    for (const auto& st : model_.stabilizers)
      if (const auto req = st->step_neighbours())  // asked once (stabilizer.hpp)
        own_sets_.push_back(
            {st.get(), *req,
             std::make_unique<WallNeighbours<Dim>>(s_.mirror_ghosts, *model_.search, *model_.kernel,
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
  /// Every wall with its geometry, motion and treatments (for cspm check).
  std::string walls_text() const {
    return describe_walls(setup_.walls, wall_treatments_, s_.mirror_ghosts);
  }

  /// The rates of every owned particle at the state ps (neighbours, approximation, boundaries,
  /// stabilizers). The ghosts go into ps itself, until the step ends: no copy of the owned
  /// particles next to them per evaluation; between plugin calls, so no plugin sees them move.
  void rates(Particles<Dim>& ps, Rates<Dim>& out) {
    auto t0 = Clock::now();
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
    return *s_.cfl * reduce(ps_.n_owned, double(INFINITY), smallest,
                            [](double a, double b) { return std::min(a, b); });
  }

  RunResult run() {
    const auto start = Clock::now();
    RunResult res;
    res.output_dir = opts_.output_dir.empty() ? s_.output_dir : opts_.output_dir;
    std::unique_ptr<VtkOutput<Dim>> vtk;
    if (opts_.write_output) prepare_output_dir(res.output_dir);
    if (opts_.write_output && s_.frames)
      vtk = std::make_unique<VtkOutput<Dim>>(res.output_dir, parse_vtk_encoding(s_.encoding),
                                             s_.fields);
    // The default thread count before anything runs in parallel (the stabilizers' set-up
    // included); run_deck set an explicit one before the scene.
    if (opts_.threads <= 0 && !std::getenv("OMP_NUM_THREADS"))
      omp_set_num_threads(int(std::clamp<Index>(ps_.n_owned / 5000, 1, omp_get_num_procs())));
    info.threads = omp_get_max_threads();
    info.deck = model_.resolved;
    for (auto& st : model_.stabilizers) st->initialize(ps_, ctx_);
    rho0_ = ps_.rho;  // h follows the density from the (possibly smoothed) initial state
    close(ps_);
    const Totals<Dim> initial = totals(ps_);
    const StabilityMonitor<Dim> monitor(ps_, s_.max_speed_factor);
    const Scalars p_initial = ps_.p;
    const PostprocessContext<Dim> pp_ctx{ps_,         setup_.walls,   setup_,
                                         *model_.eos, s_.t_end,       s_.output_times,
                                         s_.window,   res.output_dir, *model_.kernel};
    for (auto& pp : model_.postprocessors) pp->initialize(pp_ctx);
    if (auto bad = monitor.check(ps_, ps_.x, setup_.walls, 0.0, 0.0))
      throw InputError(deck_.path() + ": the initial state is invalid: " + bad->reason +
                       " at particle " + std::to_string(bad->particle));
    auto write_frame = [&](double t) {
      const auto t0 = Clock::now();
      if (vtk) {
        vtk->write_frame(ps_, t);
        if (!setup_.walls.empty()) vtk->write_walls(setup_.walls, wall_treatments_, frame_box(t));
      }
      last_frame_time_ = t;
      timer_.add("output", t0);
    };
    write_frame(0.0);
    advance_walls(0.0);  // the gas's push from the start
    auto t0 = Clock::now();

    double t = 0;
    long step = 0;
    std::size_t next_out = 0;
    Progress progress(s_.t_end, opts_.progress);
    Particles<Dim> last_good;
    std::optional<Instability<Dim>> instability;
    double dt = 0;
    spdlog::info("running {} particles in {}D to t = {} ({} threads)", ps_.n_owned, Dim, s_.t_end,
                 omp_get_max_threads());
    try {
      while (next_out < s_.output_times.size()) {
        if (step >= s_.max_steps)
          throw std::runtime_error("max_steps = " + std::to_string(s_.max_steps) +
                                   " reached at t = " + std::to_string(t));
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
              [&](Particles<Dim>& ps, Rates<Dim>& out) { rates(ps, out); },
              [&](Particles<Dim>& ps, Index b, Index e) { close(ps, b, e); });
          internal::resize_ghosts(ps_, 0);  // the rates' ghosts
        } catch (const NumericalBreakdown& e) {
          ps_ = std::move(last_good);
          instability = Instability<Dim>{std::string(e.what()) + " in step " +
                                         std::to_string(step + 1) + " (t = " + std::to_string(t) +
                                         " -> " + std::to_string(t + dt) + ")"};
          break;
        }
        timer_.add("integrate", t0);
        // Stabilizers first, so the wall conditions have the last word.
        t0 = Clock::now();
        for (auto& st : model_.stabilizers) after_step(*st);
        timer_.add("smoothing", t0);
        t0 = Clock::now();
        for (std::size_t k = 0; k < model_.boundaries.size(); ++k)
          model_.boundaries[k]->after_step(ps_, treatment_ctx(k));
        timer_.add("boundaries", t0);
        t = hits ? target : t + dt;
        ++step;
        t0 = Clock::now();
        instability = monitor.check(ps_, last_good.x, setup_.walls, t - dt, t);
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
        for (auto& pp : model_.postprocessors) pp->observe(ps_, setup_.walls, t, dt, hits);
        if (hits) {
          write_frame(t);
          ++next_out;
        }
        advance_walls(t);
        progress.update(step, t, dt);
      }
    } catch (const std::exception& e) {
      progress.finish();
      res.status = "failed";
      res.exit_code = kExitInternal;
      res.message = e.what();
      finish(res, initial, t, step, start, nullptr, vtk.get());
      throw;
    }
    progress.finish();
    if (instability) {
      res.status = "unstable";
      res.exit_code = kExitUnstable;
      res.message = instability->reason;
      if (t > last_frame_time_) write_frame(t);  // the last good state
    } else {
      res.status = "completed";
      res.exit_code = kExitCompleted;
    }
    finish(res, initial, t, step, start, instability ? &*instability : nullptr, vtk.get());
    return res;
  }

 private:
  /// Walls waiting for the incident shock start moving at the end of the step in which a
  /// particle within 2h of them first exceeds their law's trigger ratio x its initial pressure.
  void start_walls(const Scalars& p_initial, double t) {
    for (auto& w : setup_.walls) {
      const double ratio = w.motion ? w.motion->shock_trigger() : 0.0;
      if (!(ratio > 0)) continue;
      for (Index i = 0; i < ps_.n_owned; ++i)
        if (std::abs(w.distance(ps_.x.col(i), t)) < 2 * ps_.h[i] &&
            ps_.p[i] > ratio * p_initial[i]) {
          w.motion->start(t);
          spdlog::info("wall '{}' starts moving at t = {:.6g} (shock arrived)", w.name, t);
          break;
        }
    }
  }

  /// The walls the gas moves, moved on from t: each is shown the mean pressure on its faces.
  void advance_walls(double t) {
    for (const auto& w : setup_.walls) {
      if (!w.motion || !w.motion->coupled()) continue;
      find_wall_contacts(ps_, std::vector<Wall<Dim>>{w}, t, 1.0, load_contacts_);
      double sum[2] = {0, 0};
      long n[2] = {0, 0};
      for (const auto& c : load_contacts_) {
        if (c.distance < 0) continue;  // behind a one-sided wall: not gas it holds
        const int back = c.normal.dot(w.normal) < 0;
        sum[back] += ps_.p[c.particle];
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
  void refresh_treatment_walls() {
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

  /// A stabilizer's after_step, with the neighbour set it asks for (its ghosts in ps_ for the
  /// call).
  void after_step(Stabilizer<Dim>& st) {
    const auto own = std::find_if(own_sets_.begin(), own_sets_.end(),
                                  [&](const OwnSet& o) { return o.stabilizer == &st; });
    if (own == own_sets_.end()) {
      st.after_step(ps_, Neighbours<Dim>{}, ctx_);
      return;
    }
    own->search->build(ps_, ctx_.t + ctx_.dt, own->request.scale, own->request.what, own_nb_);
    st.after_step(ps_, own_nb_.view(), ctx_);
    internal::resize_ghosts(ps_, 0);
  }

  void prepare_output_dir(const std::string& dir) {
    fs::create_directories(dir);
    // Frames of an earlier run in the same folder would mix with this one's in ParaView.
    int removed = 0;
    for (const auto& e : fs::directory_iterator(dir)) {
      const std::string name = e.path().filename().string();
      const bool frame = name.rfind("particles_", 0) == 0 || name.rfind("walls_", 0) == 0;
      if ((frame && e.path().extension() == ".vtu") || name == "walls.pvd") {
        fs::remove(e.path());
        ++removed;
      }
    }
    if (removed) spdlog::info("removed {} frame files of an earlier run from {}", removed, dir);
  }

  void finish(RunResult& res, const Totals<Dim>& initial, double t, long step,
              Clock::time_point start, const Instability<Dim>* bad, VtkOutput<Dim>* vtk) {
    res.t_final = t;
    res.steps = step;
    res.particles = long(ps_.n_owned);
    res.rate_evaluations = rate_evaluations_;
    res.pair_entries = pair_entries_;
    for (auto& pp : model_.postprocessors) {
      pp->finish(ps_, setup_.walls, t);
      res.errors.merge(pp->errors());
    }
    res.wall_seconds = seconds_since(start);
    res.phase_seconds = timer_.totals();
    if (!opts_.write_output) return;
    const auto t0 = Clock::now();
    write_text_atomically((fs::path(res.output_dir) / "final.csv").string(), csv_text(ps_));
    timer_.add("output", t0);
    res.wall_seconds = seconds_since(start);
    write_summary(res, initial, bad, vtk);
  }

  /// The particles and the walls' points at time t, with a margin of the largest support: the
  /// box infinite walls are clipped to in the walls frame at t (one pass over the particles, a
  /// small part of writing their frame).
  Eigen::AlignedBox<double, Dim> frame_box(double t) const {
    Eigen::AlignedBox<double, Dim> box;
    for (Index i = 0; i < ps_.n_owned; ++i) box.extend(Vec<Dim>(ps_.x.col(i)));
    for (const auto& w : setup_.walls) box.extend(Vec<Dim>(w.point + w.shift(t)));
    const double margin = model_.kernel->support() * (ps_.n_owned ? ps_.h.maxCoeff() : 0.0);
    box.min().array() -= margin;
    box.max().array() += margin;
    return box;
  }

  void write_summary(const RunResult& res, const Totals<Dim>& initial, const Instability<Dim>* bad,
                     VtkOutput<Dim>* vtk) {
    std::map<std::string, double> stats = model_.approximation->statistics();
    for (const auto& st : model_.stabilizers) stats.merge(st->statistics());
    for (const auto& b : model_.boundaries) stats.merge(b->statistics());
    stats["neighbour_searches"] = double(rate_search_->verlet().builds());
    stats["neighbour_list_updates"] = double(rate_search_->verlet().updates());
    double own_builds = 0, own_updates = 0;
    for (const auto& o : own_sets_) {
      own_builds += double(o.search->verlet().builds());
      own_updates += double(o.search->verlet().updates());
    }
    stats["stabilizer_neighbour_searches"] = own_builds;
    stats["stabilizer_neighbour_list_updates"] = own_updates;
    const Totals<Dim> final_t = totals(ps_);
    const SummaryInput<Dim> in{
        .result = res,
        .deck = deck_,
        .settings = s_,
        .plugins = model_.used,
        .statistics = stats,
        .walls = setup_.walls,
        .add_parts =
            [&](Json& summary) {
              for (const auto& pp : model_.postprocessors) pp->write(summary, res.output_dir);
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
    write_text_atomically((fs::path(res.output_dir) / "summary.json").string(), summary_json(in));
  }

  const Deck& deck_;
  RunOptions opts_;
  Model<Dim> model_;
  const Settings& s_;
  SceneSetup<Dim> setup_;
  Particles<Dim> ps_;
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
    return std::to_string(sim.particles()) + " particles in " + std::to_string(dim()) +
           "D, t_end = " + std::to_string(s.t_end) + "\n" + sim.walls_text();
  });
}

RunResult run_deck(const Deck& deck, const RunOptions& options) {
  load_plugins(deck);
  const Settings s = read_settings(deck);
  if (options.threads > 0) omp_set_num_threads(options.threads);  // the scene's set-up too
  RunInfo info;
  info.command = options.command;
  info.date = iso8601_utc(std::chrono::system_clock::now());
  info.host = host_name();
  // The log starts before the model is built, so that its warnings are in it too.
  std::optional<RunLog> log;
  if (options.write_output) {
    const std::string dir = options.output_dir.empty() ? s.output_dir : options.output_dir;
    fs::create_directories(dir);
    log.emplace((fs::path(dir) / "run.log").string());
    log->note("cspm " CSPM_VERSION " (plugin ABI " + std::to_string(CSPM_PLUGIN_ABI_VERSION) +
              ", " CSPM_BUILD_FLAVOUR ") on " + (info.host.empty() ? "?" : info.host) + ", " +
              info.date);
    if (!info.command.empty()) log->note("command: " + command_text(info.command));
    log->note("deck: " + deck.path());
  }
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
