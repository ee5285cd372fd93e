#include "coupling/in_situ.h"

#include <algorithm>
#include <cmath>

namespace cairn::coupling
{
  using dem::Vec2;

  Mat2
  ring_stress(const dem::Simulation &sim, const double r_hi, const double r_lo)
  {
    return sim.average_stress(
      [&](const Vec2 &x) {
        const double r = x.norm();
        return r < r_hi && r >= r_lo;
      },
      M_PI * (r_hi * r_hi - r_lo * r_lo));
  }

  double
  worst_ring_error(const dem::Simulation &sim,
                   const Mat2            &sigma0,
                   const double           r_hi,
                   const int              rings)
  {
    double worst = 0;
    for (int k = 0; k < rings; ++k)
      {
        const double r0 = r_hi * std::sqrt(k / double(rings)),
                     r1 = r_hi * std::sqrt((k + 1) / double(rings));
        const Mat2 s =
          sim.average_stress([&](const Vec2 &x) { return x.norm() >= r0 && x.norm() < r1; },
                             M_PI * (r1 * r1 - r0 * r0));
        worst = std::max(worst, relative_error(s, sigma0));
      }
    return worst;
  }

  std::uint64_t
  strain_increment(CoupledZone                                   &zone,
                   Mat2                                          &eps,
                   const Mat2                                    &d,
                   const std::function<void(const RelaxState &)> &at_exchange)
  {
    eps += d;
    zone.sim.displace([&](const dem::Balls::Record &b) -> Vec2 { return d * b.x; });
    zone.cpl.set_reference_strain(eps);
    zone.cpl.exchange();
    RelaxControl c = zone.control;
    if (at_exchange)
      c.at_exchange = at_exchange;
    return zone.cpl.relax(c, zone.progress).steps;
  }

  void
  install_in_situ(CoupledZone                                        &zone,
                  const InSituTarget                                 &target,
                  const Mat2                                          sigma_start,
                  InSituState                                        &state,
                  const std::function<void(const InSituIteration &)> &record,
                  const InSituCheckpoints                            &checkpoints)
  {
    const InSituPoint *start = checkpoints.start;
    double             error = 1; // a resumed installation is inside an iteration: above tolerance
    for (int it = start ? start->iteration : 0; it < target.iterations && error > target.tolerance;
         ++it)
      {
        // The constants and the stress change only at the end of an iteration: a resumed one
        // has the same increment.
        const Mat2    deps  = state.lame.strain(target.sigma0 - state.sigma);
        const int     parts = it == 0 ? target.first_parts : 1;
        std::uint64_t steps = start ? start->steps : 0;
        for (int p = start ? start->part : 0; p < parts; ++p)
          {
            std::function<void(const RelaxState &)> at_exchange;
            if (checkpoints.at_exchange)
              at_exchange = [&, it, p](const RelaxState &s) {
                checkpoints.at_exchange({it, p, steps, s});
              };
            if (start)
              {
                // The checkpoint's part: its increment and exchange are in the restored zone
                // (eps included); its relaxation continues.
                RelaxControl c = zone.control;
                c.at_exchange  = at_exchange;
                c.start        = &start->relax;
                steps += zone.cpl.relax(c, zone.progress).steps;
                start = nullptr;
              }
            else
              steps += strain_increment(zone, state.eps, deps / parts, at_exchange);
          }
        state.steps += steps;
        state.sigma = ring_stress(zone.sim, target.measure_radius);
        error       = relative_error(state.sigma, target.sigma0);
        state.lame  = Lame::fit(state.eps, state.sigma - sigma_start);
        if (record)
          record({it, steps, state.eps, state.sigma, error, state.lame});
      }
  }

  ProbeResult
  probe_constants(CoupledZone &zone,
                  const double measure_radius,
                  InSituState &state,
                  const double fraction)
  {
    ProbeResult p;
    const Mat2  s_before = ring_stress(zone.sim, measure_radius);
    const Mat2  probe    = fraction * state.eps;
    p.steps += strain_increment(zone, state.eps, probe);
    const Mat2 s_after = ring_stress(zone.sim, measure_radius);
    p.steps += strain_increment(zone, state.eps, -probe);
    state.steps += p.steps;
    p.lame      = Lame::fit(probe, s_after - s_before);
    state.lame  = p.lame;
    state.sigma = ring_stress(zone.sim, measure_radius);
    return p;
  }
} // namespace cairn::coupling
