#include "coupling/excavation.h"

#include <deal.II/base/mpi.h>

#include <mpi.h>

#include <stdexcept>
#include <string>

namespace cairn::coupling
{
  using dem::Vec2;

  namespace
  {
    /// Every rank's `local` values, in rank order, on every rank (`n_per` MPI items of type
    /// `type` per value).
    template <typename T>
    std::vector<T>
    all_gather(const std::vector<T> &local, MPI_Datatype type, int n_per, MPI_Comm comm)
    {
      int n = static_cast<int>(local.size()), size = 0;
      MPI_Comm_size(comm, &size);
      std::vector<int> counts(size), displs(size, 0);
      MPI_Allgather(&n, 1, MPI_INT, counts.data(), 1, MPI_INT, comm);
      for (int r = 1; r < size; ++r)
        displs[r] = displs[r - 1] + counts[r - 1];
      std::vector<T> all(displs[size - 1] + counts[size - 1]);
      for (int r = 0; r < size; ++r)
        {
          counts[r] *= n_per;
          displs[r] *= n_per;
        }
      MPI_Allgatherv(
        local.data(), n_per * n, type, all.data(), counts.data(), displs.data(), type, comm);
      return all;
    }
  } // namespace

  void
  Supports::apply(dem::Simulation &sim, const double factor) const
  {
    for (std::size_t k = 0; k < ids.size(); ++k)
      sim.set_external_force(ids[k], factor * force[k]);
  }

  Opening
  excavate(dem::Simulation &sim,
           const double     radius,
           const double     wall_width,
           const double     support_reach)
  {
    MPI_Comm comm = sim.comm();
    Opening  o;
    for (const auto &b : sim.gather_balls())
      if (b.x.norm() >= radius && b.x.norm() < radius + wall_width)
        o.wall[b.id] = b.x;
    o.removed =
      sim.remove_balls([&](const dem::Balls::Record &b, int) { return b.x.norm() < radius; }, true);
    {
      // Invariant: nothing is left inside the opening (a removal that flagged the wrong slots
      // would keep balls there and delete others).
      long        inside = 0;
      const auto &b      = sim.balls();
      for (std::size_t i = 0; i < b.n_owned; ++i)
        inside += b.x[i].norm() < radius ? 1 : 0;
      inside = dealii::Utilities::MPI::sum(inside, comm);
      if (inside > 0)
        throw std::logic_error("excavation: " + std::to_string(inside) +
                               " balls left inside the excavated radius");
    }
    sim.refresh_forces(); // the removed balls' contacts gone: what is left is their support
    Supports    local;
    const auto &b = sim.balls();
    for (std::size_t i = 0; i < b.n_owned; ++i)
      if (b.x[i].norm() < radius + support_reach)
        {
          local.ids.push_back(b.id[i]);
          local.force.push_back(-b.f[i]);
          local.x.push_back(b.x[i]);
        }
    o.supports.ids   = all_gather(local.ids, MPI_INT64_T, 1, comm);
    o.supports.force = all_gather(local.force, MPI_DOUBLE, 2, comm);
    o.supports.x     = all_gather(local.x, MPI_DOUBLE, 2, comm);
    o.supports.apply(sim, 1.0);
    return o;
  }

  void
  predict(CoupledZone             &zone,
          const Supports          &supports,
          const double             factor,
          fem::ElasticFarField<2> &predictor)
  {
    supports.apply(zone.sim, factor);
    zone.sim.refresh_forces();
    zone.cpl.coarse_correction(predictor);
    zone.cpl.exchange();
  }

  void
  run_stages(CoupledZone             &zone,
             const Supports          &supports,
             fem::ElasticFarField<2> &predictor,
             const StageControl      &control,
             const StageStart        &start,
             const StageHooks        &hooks)
  {
    if (control.at_once && control.stages != 1)
      throw std::logic_error("run_stages: the release all at once is one stage");
    for (unsigned int k = start.done + 1; k <= control.stages; ++k)
      {
        const double lambda    = relaxation(k, control.stages);
        const bool   continued = start.running == k;
        if (!continued && control.at_once)
          supports.apply(zone.sim, 0.0); // all at once: no predictor
        else if (!continued)
          predict(zone, supports, 1 - lambda, predictor);
        RelaxControl rc = zone.control;
        rc.min_steps    = control.min_steps;
        rc.quiet_steps  = control.quiet_steps;
        if (control.at_once)
          {
            // The dynamic phase first: no convergence and no coarse correction before its end.
            rc.min_steps += control.dynamic_steps;
            rc.max_steps += control.dynamic_steps;
            rc.coarse_every = control.at_once_coarse_every;
            rc.coarse_from  = control.dynamic_steps;
          }
        if (continued)
          rc.start = &start.relax;
        // A dynamic phase's exchanges are those whose step count had not reached its end
        // before the exchange: the one that reaches it is the last.
        std::uint64_t before = continued ? start.relax.result.steps : 0;
        if (hooks.at_exchange || (control.at_once && hooks.in_dynamic_phase))
          rc.at_exchange = [&, k](const RelaxState &s) {
            if (control.at_once && hooks.in_dynamic_phase && before < control.dynamic_steps)
              hooks.in_dynamic_phase(s);
            before = s.result.steps;
            if (hooks.at_exchange)
              hooks.at_exchange(k, s);
          };
        const bool        coarse = control.at_once ? control.at_once_coarse_every > 0 :
                                                     control.coarse;
        const RelaxResult r = zone.cpl.relax(rc, zone.progress, coarse ? &predictor : nullptr);
        if (hooks.after_stage)
          hooks.after_stage(k, lambda, r);
      }
  }

  WallDisplacement
  elastic_wall_displacement(FarFields &far, const Opening &opening)
  {
    int rank = 0;
    MPI_Comm_rank(far.comm(), &rank);
    std::vector<Vec2> points, forces;
    for (std::size_t k = 0; rank == 0 && k < opening.supports.x.size(); ++k)
      {
        points.push_back(opening.supports.x[k]);
        forces.push_back(-opening.supports.force[k]);
      }
    WallDisplacement w;
    for (const auto &[id, X] : opening.wall)
      w.X.push_back(X);
    w.u = far.predictor_response(points, forces, w.X);
    return w;
  }
} // namespace cairn::coupling
