// The tunnel scene's results and report: the analyses of the final state (depth of failure,
// wall convergence, wall stress), the summary keys, report lines, CSV files and figures.
#include <deal.II/base/mpi.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "cases/scenes/tunnel.h"
#include "fem/kirsch.h"

namespace cairn::tunnel
{
  using dem::Vec2;

  InstallationLog::InstallationLog(const RunContext &ctx)
    : csv_(ctx.output_dir / "installation.csv",
           {"iteration",
            "steps",
            "eps_xx",
            "eps_yy",
            "eps_xy",
            "sigma_xx_MPa",
            "sigma_yy_MPa",
            "sigma_xy_MPa",
            "relative_error",
            "lambda_GPa",
            "mu_GPa"},
           ctx.comm)
    , pcout_(ctx.pcout)
  {}

  InstallationLog::InstallationLog(const RunContext &ctx, const std::uint64_t bytes)
    : csv_(ctx.output_dir / "installation.csv", ctx.comm, bytes)
    , pcout_(ctx.pcout)
  {}

  void
  InstallationLog::operator()(const coupling::InSituIteration &i)
  {
    const Mat2 &e = i.eps, &s = i.sigma;
    csv_.row({double(i.iteration),
              double(i.steps),
              e(0, 0),
              e(1, 1),
              e(0, 1),
              -s(0, 0) / 1e6,
              -s(1, 1) / 1e6,
              -s(0, 1) / 1e6,
              i.error,
              i.lame.lambda / 1e9,
              i.lame.mu / 1e9});
    pcout_ << "tunnel: installation " << i.iteration << ": " << i.steps << " steps, mean stress "
           << -s(0, 0) / 1e6 << ", " << -s(1, 1) / 1e6 << ", " << -s(0, 1) / 1e6 << " MPa, error "
           << i.error << "; lambda " << i.lame.lambda / 1e9 << " GPa, mu " << i.lame.mu / 1e9
           << " GPa" << std::endl;
  }

  void
  Report::in_situ(Summary &summary) const
  {
    const Mat2                           &sigma_zone = state.in_situ.sigma;
    const InSituMeasures                 &m          = state.measures;
    const fem::ElasticFarFieldParameters &fp         = far.parameters();
    const fem::ElasticFarField<2>        *fe         = far.tied();
    ctx.pcout << "tunnel: in-situ state: zone mean stress " << -sigma_zone(0, 0) / 1e6 << ", "
              << -sigma_zone(1, 1) / 1e6 << ", " << -sigma_zone(0, 1) / 1e6 << " MPa (error "
              << m.zone_error << ", worst of 3 rings " << m.ring_error
              << "), far field in the band: mean error " << m.band.mean_error << ", pointwise "
              << m.band.scatter << "; far field E " << fp.youngs_modulus / 1e9 << " GPa, nu "
              << fp.poisson_ratio << ", " << (fe ? fe->n_dofs() : 0) << " dofs; " << m.cracks
              << " cracks" << std::endl;
    summary.set("contact_model", dem::model_name(prm.dem.ball_law));
    summary.set("dem_balls", sim.total_balls() + (resuming ? state.opening.removed : 0));
    summary.set("band_balls", cpl.band_balls());
    summary.set("bonds_installed", state.n_bonds);
    summary.set("bond_type", bond_type_name(prm.bonds.type));
    summary.set("porosity", state.porosity);
    summary.set("fem_dofs", static_cast<long>(fe ? fe->n_dofs() : 0));
    summary.set("far_field", std::string(prm.full_particle_model() ? "none" : "coupled"));
    summary.set("box_width_m", prm.far_field.width);
    summary.set("zone_inner_radius_m", g.r_in);
    summary.set("band_outer_radius_m", g.r_out);
    summary.set("sigma_c_MPa", prm.sigma_c / 1e6);
    summary.set("sigma1_MPa", prm.sigma1 / 1e6);
    summary.set("sigma3_MPa", prm.sigma3 / 1e6);
    summary.set("sigma_max_over_sigma_c", prm.sigma_max_over_sigma_c);
    summary.set("measured_lambda_GPa", state.in_situ.lame.lambda / 1e9);
    summary.set("measured_mu_GPa", state.in_situ.lame.mu / 1e9);
    summary.set("far_field_youngs_modulus_GPa", fp.youngs_modulus / 1e9);
    summary.set("far_field_poisson_ratio", fp.poisson_ratio);
    summary.set("in_situ_zone_stress_error", m.zone_error);
    summary.set("in_situ_cracks", m.cracks);
    summary.set("in_situ_band_stress_error", m.band.mean_error);
    summary.set("in_situ_band_stress_scatter", m.band.scatter);
    summary.set("in_situ_ring_stress_error", m.ring_error);
    summary.set("in_situ_tie_force_sum_N", m.tie_sum.norm());
    summary.set("in_situ_tie_force_mean_N", m.tie_magnitude / std::max(1L, m.tie_balls));
    summary.set("time_step_s", sim.time_step());
  }

  CsvWriter
  Report::stage_history() const
  {
    return resuming ? CsvWriter(ctx.output_dir / "stages.csv", ctx.comm, state.stages_bytes) :
                      CsvWriter(ctx.output_dir / "stages.csv",
                                {"stage",
                                 "relaxation",
                                 "steps",
                                 "exchanges",
                                 "ratio",
                                 "cracks_tension",
                                 "cracks_shear",
                                 "u_r_crown_mm",
                                 "u_r_sidewall_mm",
                                 "converged",
                                 "dynamic_steps"},
                                ctx.comm);
  }

  void
  Report::stage(CsvWriter                   &history,
                const unsigned int           k,
                const double                 lambda,
                const coupling::RelaxResult &r,
                BallVtkSeries               &vtk,
                BondVtkSeries               &bond_vtk) const
  {
    const auto  &d         = sim.diagnostics();
    const double theta_max = prm.theta_max();
    const auto   all       = sim.gather_balls(); // for the convergence and the crack map
    const double uc = coupling::wall_convergence(all, state.opening.wall, theta_max, ctx.comm);
    const double us =
      coupling::wall_convergence(all, state.opening.wall, theta_max - M_PI / 2, ctx.comm);
    history.row({double(k),
                 lambda,
                 double(r.steps),
                 double(r.exchanges),
                 r.ratio,
                 double(d.cracks_tension),
                 double(d.cracks_shear),
                 uc * 1e3,
                 us * 1e3,
                 double(r.converged),
                 double(prm.release_at_once ? state.dynamic_end_steps : 0)});
    ctx.pcout << "tunnel: " << (prm.release_at_once ? "release all at once, " : "") << "stage "
              << k << "/" << prm.stages << " (relaxation " << lambda
              << "): " << r.steps << " steps, ratio " << r.ratio
              << (r.converged ? "" : " (not converged)") << ", cracks " << d.cracks_tension
              << " tension + " << d.cracks_shear << " shear, u_r crown " << uc * 1e3
              << " mm, side wall " << us * 1e3 << " mm" << std::endl;
    vtk.write(sim);
    bond_vtk.write(sim);
    if (far.tied())
      far.tied()->output_results(ctx.output_dir.string(), k, lambda);
    const auto cracks = sim.gather_cracks();
    if (dealii::Utilities::MPI::this_mpi_process(ctx.comm) == 0)
      write_crack_map(ctx.output_dir / ("crack_map_stage_" + std::to_string(k) + ".svg"),
                      std::string("cracks after stage ") + std::to_string(k) + " (" +
                        std::to_string(cracks.size()) + ")",
                      all,
                      cracks,
                      Vec2(-g.r_in, -g.r_in),
                      Vec2(g.r_in, g.r_in));
  }

  void
  Report::sigma_theta_profile(const coupling::WallStress &ws, const double theta_max) const
  {
    // The first ring (r < a + 0.8 m) holds the wall's rough layer of balls.
    const double        a = prm.radius, rmean = g.rmean, r_in = g.r_in;
    const double        w = 4 * rmean;
    std::vector<double> rm, sc, kc, ss, kss, lc, lkc, ls, lks;
    for (double r0 = a; r0 + w <= r_in - rmean; r0 += w)
      {
        const auto c    = ws.balls(theta_max, r0, r0 + w);
        const auto sd   = ws.balls(theta_max - M_PI / 2, r0, r0 + w);
        const auto lw_c = ws.contact_points(theta_max, r0, r0 + w);
        const auto lw_s = ws.contact_points(theta_max - M_PI / 2, r0, r0 + w);
        rm.push_back((r0 + 0.5 * w) / a);
        sc.push_back(c.first / 1e6);
        kc.push_back(c.second / 1e6);
        ss.push_back(sd.first / 1e6);
        kss.push_back(sd.second / 1e6);
        lc.push_back(lw_c.first / 1e6);
        lkc.push_back(lw_c.second / 1e6);
        ls.push_back(lw_s.first / 1e6);
        lks.push_back(lw_s.second / 1e6);
      }
    CsvWriter prof(ctx.output_dir / "sigma_theta_profile.csv",
                   {"r_over_a",
                    "sigma_theta_crown_MPa",
                    "kirsch_crown_MPa",
                    "sigma_theta_sidewall_MPa",
                    "kirsch_sidewall_MPa",
                    "contact_point_crown_MPa",
                    "kirsch_ring_crown_MPa",
                    "contact_point_sidewall_MPa",
                    "kirsch_ring_sidewall_MPa"},
                   ctx.comm);
    for (std::size_t k = 0; k < rm.size(); ++k)
      prof.row({rm[k], sc[k], kc[k], ss[k], kss[k], lc[k], lkc[k], ls[k], lks[k]});
    if (dealii::Utilities::MPI::this_mpi_process(ctx.comm) == 0)
      write_svg_plot(ctx.output_dir / "sigma_theta_profile.svg",
                     {"sigma_theta beside the tunnel (sector rings of 4 R_mean, +-10 deg)",
                      "r / a",
                      "sigma_theta (MPa)"},
                     {{"balls of the ring, crown", rm, sc, true, false},
                      {"contact points of the ring, crown", rm, lc, true, false},
                      {"Kirsch, crown", rm, kc, false, true},
                      {"balls of the ring, side wall", rm, ss, true, false},
                      {"contact points of the ring, side wall", rm, ls, true, false},
                      {"Kirsch, side wall", rm, kss, false, true}});
  }

  /// The depth of failure (docs/tunnel.md: windows 2 R_mean wide slid outward from the wall within
  /// +-15 degrees of the sigma_max axis on each side, failed when the broken fraction of
  /// their initial bonds reaches `failure density`; a notch's depth is the outer edge of its
  /// failed windows contiguous with the wall; r_f the deeper notch).
  void
  Report::depth_of_failure(Results &z) const
  {
    const Parameters &p = prm;
    const double      a = p.radius;
    z.theta_max         = p.theta_max();
    z.cracks            = sim.gather_cracks();
    z.all               = sim.gather_balls();
    const double bonds_per_area =
      state.n_bonds / (p.full_particle_model() ? p.far_field.width * p.far_field.width :
                                                 M_PI * g.r_pack * g.r_pack);
    const double w      = 2 * g.rmean;
    const int    nb     = static_cast<int>((g.r_in - a) / w);
    const auto   depths = [&](double step) {
      return coupling::failure_depths(
        z.cracks,
        {a, a + nb * w, z.theta_max, notch_half_angle, w, step, p.failure_density * bonds_per_area},
        ctx.comm);
    };
    // Windows slid in steps of R_mean / 4 (an eighth of their width); the fixed grid of
    // rings anchored at the wall (step = width) beside it.
    z.rf_side        = depths(0.25 * g.rmean);
    z.rf             = std::max(z.rf_side[0], z.rf_side[1]);
    const auto rings = depths(2 * g.rmean);
    z.rf_rings       = std::max(rings[0], rings[1]);
    z.martin         = 0.49 + 1.25 * p.sigma_max_over_sigma_c;
  }

  std::pair<double, double>
  Report::convergence(Results &z) const
  {
    depth_of_failure(z);
    return {
      -coupling::wall_convergence(z.all, state.opening.wall, z.theta_max, ctx.comm),
      -coupling::wall_convergence(z.all, state.opening.wall, z.theta_max - M_PI / 2, ctx.comm)};
  }

  /// The depth of failure, the wall's convergence against Kirsch and against the elastic
  /// solution of the same box, sigma_theta beside it.
  Results
  Report::analyse() const
  {
    const Parameters &p = prm;
    const double      a = p.radius;
    Results           z;
    depth_of_failure(z);
    z.uc = coupling::wall_convergence(z.all, state.opening.wall, z.theta_max, ctx.comm);
    z.us = coupling::wall_convergence(z.all, state.opening.wall, z.theta_max - M_PI / 2, ctx.comm);
    // Kirsch (plane strain, the far field's G and nu): u_r at the wall.
    const auto               &fp = far.parameters();
    const double              G  = fp.youngs_modulus / (2 * (1 + fp.poisson_ratio));
    const fem::KirschSolution ks{
      a, p.sigma1, p.sigma3, p.sigma1_angle * M_PI / 180, G, fp.poisson_ratio};
    z.uc_k = ks.polar_displacement(a, z.theta_max).u_r;
    z.us_k = ks.polar_displacement(a, z.theta_max - M_PI / 2).u_r;
    // The elastic reference of the same box and boundary (the 70 m box is not Kirsch's
    // infinite plate, REFERENCE.md 4.3): the released supports, -f_support at the wall
    // balls, on the predictor alone; its u_r averaged like the balls' (wall balls, +-10 deg).
    const auto wall = coupling::elastic_wall_displacement(far, state.opening);
    z.uc_e          = coupling::mean_radial_displacement(wall.X, wall.u, z.theta_max, ctx.comm);
    z.us_e = coupling::mean_radial_displacement(wall.X, wall.u, z.theta_max - M_PI / 2, ctx.comm);
    // sigma_theta beside the wall within 10 degrees of the axes, PFC's measurement region of
    // whole balls (WallStress::balls, against Kirsch at their centres) in the ring
    // a + 2 R_max < r < a + 2 R_max + 4 R_mean: the first layer of balls is left out, the
    // excavated wall is rough at the ball scale (balls that stick out of the cut carry
    // little) and is a boundary layer of the packing, not of the continuum. The contact
    // points of a layered packing lie on rows: a ring whose edge falls between rows holds
    // two rows or three against the same area, and their average (WallStress::contact_points,
    // in the profile) swings by +-10 % from ring to ring; the balls' measure has the rows'
    // balls in numerator and denominator and does not.
    const coupling::WallStress ws{sim,
                                  [&ks](double r, double th) {
                                    return ks.polar_stress(r, th).sigma_theta;
                                  },
                                  z.all,
                                  state.porosity,
                                  ctx.comm};
    const double               r0 = a + 2 * p.specimen.genesis.rmax, r1 = r0 + 4 * g.rmean;
    std::tie(z.st_crown, z.st_crown_k) = ws.balls(z.theta_max, r0, r1);
    std::tie(z.st_side, z.st_side_k)   = ws.balls(z.theta_max - M_PI / 2, r0, r1);
    sigma_theta_profile(ws, z.theta_max);
    return z;
  }

  void
  Report::results(const Results &z, Summary &summary) const
  {
    const double a    = prm.radius;
    const bool   root = dealii::Utilities::MPI::this_mpi_process(ctx.comm) == 0;
    const auto  &d    = sim.diagnostics();
    summary.set("depth_of_failure_ratio", z.rf / a);
    // The two notches: along theta_max (the crown for horizontal sigma1) and opposite.
    summary.set("depth_of_failure_ratio_crown", z.rf_side[0] / a);
    summary.set("depth_of_failure_ratio_invert", z.rf_side[1] / a);
    summary.set("depth_of_failure_ratio_rings", z.rf_rings / a);
    summary.set("martin_depth_ratio", z.martin);
    summary.set("release", std::string(prm.release_at_once ? "at once" : "staged"));
    if (prm.release_at_once)
      {
        summary.set("release_dynamic_steps", static_cast<long>(state.dynamic_end_steps));
        summary.set("release_dynamic_cracks", state.dynamic_end_cracks - state.measures.cracks);
        summary.set("release_dynamic_rf_over_a", state.dynamic_end_rf);
        summary.set("release_dynamic_convergence_crown_m", state.dynamic_end_uc);
        summary.set("release_dynamic_convergence_wall_m", state.dynamic_end_us);
        summary.set("release_peak_kinetic_energy_J", state.dynamic_peak_kinetic);
      }
    if (prm.track_energy && !resuming)
      {
        const auto &e = sim.diagnostics();
        summary.set("excavation_damping_work_J", e.damping_work - state.energy0[0]);
        summary.set("excavation_slip_work_J", e.slip_work - state.energy0[1]);
        summary.set("excavation_viscous_work_J", e.viscous_work - state.energy0[2]);
        summary.set("excavation_bond_break_energy_J", e.bond_break_energy - state.energy0[3]);
      }
    // A last stage that ended at `maximum stage steps` before it settled (bonds still
    // breaking or out of balance): the notch was still growing, r_f/a is a lower bound.
    summary.set("excavation_converged", state.last_stage_converged != 0);
    summary.set("stages_not_converged", state.stages_not_converged);
    summary.set("cracks_tension", d.cracks_tension);
    summary.set("cracks_shear", d.cracks_shear);
    summary.set("cracks_total", d.cracks_tension + d.cracks_shear);
    summary.set("excavation_cracks", d.cracks_tension + d.cracks_shear - state.measures.cracks);
    summary.set("wall_convergence_crown_m", -z.uc);
    summary.set("wall_convergence_sidewall_m", -z.us);
    summary.set("kirsch_convergence_crown_m", -z.uc_k);
    summary.set("kirsch_convergence_sidewall_m", -z.us_k);
    summary.set("elastic_box_convergence_crown_m", -z.uc_e);
    summary.set("elastic_box_convergence_sidewall_m", -z.us_e);
    summary.set("sigma_theta_crown_MPa", z.st_crown / 1e6);
    summary.set("sigma_theta_sidewall_MPa", z.st_side / 1e6);
    summary.set("kirsch_sigma_theta_crown_MPa", z.st_crown_k / 1e6);
    summary.set("kirsch_sigma_theta_sidewall_MPa", z.st_side_k / 1e6);
    summary.set("balls_removed", state.opening.removed);
    summary.set("steps", static_cast<long>(state.total_steps));
    {
      // Peak resident memory (largest rank x ranks) per ball and per far-field dof.
      const int    ranks = dealii::Utilities::MPI::n_mpi_processes(ctx.comm);
      const double mem   = peak_memory_bytes(ctx.comm) * ranks;
      summary.set("peak_memory_bytes", mem);
      summary.set("bytes_per_ball", mem / std::max(1L, sim.total_balls() + state.opening.removed));
      summary.set("predictor_dofs", static_cast<long>(far.predictor().n_dofs()));
    }
    if (root)
      {
        write_cracks_csv(ctx.output_dir / "cracks.csv", z.cracks);
        write_crack_map(ctx.output_dir / "crack_map.svg",
                        "cracks at the end: " + std::to_string(d.cracks_tension) + " tension, " +
                          std::to_string(d.cracks_shear) +
                          " shear; r_f/a = " + std::to_string(z.rf / a).substr(0, 4),
                        z.all,
                        z.cracks,
                        Vec2(-g.r_in, -g.r_in),
                        Vec2(g.r_in, g.r_in));
        wall_crack_map(z, "crack_map_wall.svg", "");
      }
    ctx.pcout << "tunnel: depth of failure r_f/a = " << z.rf / a
              << " (Martin et al. 1999: " << z.martin << " +- 0.1), cracks " << d.cracks_tension
              << " tension + " << d.cracks_shear << " shear; convergence crown " << -z.uc * 1e3
              << " mm (Kirsch " << -z.uc_k * 1e3 << "), side wall " << -z.us * 1e3 << " mm (Kirsch "
              << -z.us_k * 1e3 << "; elastic solution of the same box: crown " << -z.uc_e * 1e3
              << ", side wall " << -z.us_e * 1e3 << " mm"
              << "); sigma_theta crown " << z.st_crown / 1e6 << " MPa (Kirsch "
              << z.st_crown_k / 1e6 << "), side wall " << z.st_side / 1e6 << " (Kirsch "
              << z.st_side_k / 1e6 << ")" << std::endl;
    // Cracks that reach the particle zone's last metres: the failure runs into the coupling
    // band, where the far field's elastic response takes over; the zone was too small.
    long near_edge = 0;
    if (root && !prm.full_particle_model())
      for (const auto &c : z.cracks)
        near_edge += std::hypot(c.x, c.y) > g.r_in - prm.margin;
    MPI_Bcast(&near_edge, 1, MPI_LONG, 0, ctx.comm);
    summary.set("cracks_near_zone_edge", near_edge);
    if (near_edge > 0)
      ctx.pcout << "tunnel: warning: " << near_edge
                << " cracks within Tunnel/margin = " << prm.margin
                << " m of the particle zone's edge (r = " << g.r_in
                << " m): the failure reaches the coupling band; a larger Tunnel/zone radius "
                   "would model it"
                << std::endl;
    if (!state.last_stage_converged)
      ctx.pcout << "tunnel: warning: the last stage ended at Tunnel/maximum stage steps before "
                   "it settled (bonds still breaking or the unbalanced-force ratio above its "
                   "tolerance); r_f/a is a lower bound (raise the limit to let the notch settle)"
                << std::endl;
  }

  void
  Report::wall_crack_map(const Results &z, const std::string &file, const std::string &when) const
  {
    const double a = prm.radius, theta_max = z.theta_max;
    // crack_map_wall.svg: the final cracks within 2 a of the axis (or the zone), with what
    // the depth of failure measured drawn over them: the tunnel wall, the two +-15 degree
    // sectors, each notch's depth r_f (solid) and Martin's depth (dashed, where in view).
    const double       L = std::min(g.r_in, 2 * a), half = notch_half_angle;
    std::ostringstream o;
    const double       px = 2 * L / 700; // one pixel (m)
    const auto at  = [](double r, double t) { return Vec2(r * std::cos(t), r * std::sin(t)); };
    const auto arc = [&](double r, double t0, double t1, const std::string &style) {
      const Vec2 p0 = at(r, t0), p1 = at(r, t1);
      o << "<path d='M " << p0.x() << " " << p0.y() << " A " << r << " " << r << " 0 0 1 " << p1.x()
        << " " << p1.y() << "' fill='none' " << style << "/>\n";
    };
    o << "<circle cx='0' cy='0' r='" << a << "' fill='none' stroke='black' stroke-width='" << px
      << "'/>\n";
    const double martin = z.martin * a;
    for (int side = 0; side < 2; ++side)
      {
        const double t = theta_max + side * M_PI;
        for (const double e : {t - half, t + half})
          {
            const Vec2 p0 = at(a, e), p1 = at(1.5 * L, e);
            o << "<line x1='" << p0.x() << "' y1='" << p0.y() << "' x2='" << p1.x() << "' y2='"
              << p1.y() << "' stroke='#555' stroke-width='" << px << "' stroke-dasharray='"
              << 4 * px << "," << 4 * px << "'/>\n";
          }
        arc(z.rf_side[side],
            t - half,
            t + half,
            "stroke='black' stroke-width='" + std::to_string(3 * px) + "'");
        if (martin < L)
          arc(martin,
              t - half,
              t + half,
              "stroke='#2ca02c' stroke-width='" + std::to_string(2 * px) + "' stroke-dasharray='" +
                std::to_string(8 * px) + "," + std::to_string(5 * px) + "'");
      }
    std::ostringstream title;
    title.precision(3);
    title << when << "r_f/a: crown " << z.rf_side[0] / a << ", invert " << z.rf_side[1] / a
          << " (black; sectors +-15 deg); Martin " << z.martin
          << (martin < L ? " (green)" : " (out of view)");
    write_crack_map(
      ctx.output_dir / file, title.str(), z.all, z.cracks, Vec2(-L, -L), Vec2(L, L), o.str());
  }
} // namespace cairn::tunnel
