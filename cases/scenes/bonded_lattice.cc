// Elastic bonded hexagonal lattice against its closed form (REFERENCE.md 3.3).
// Equal discs on a hexagonal lattice at spacing 2R (touching), joined by parallel bonds that
// cannot break, in parallel with the linear contacts. The outer layers of balls are driven
// affinely to a small uniaxial strain eps_xx (eps_yy = 0), the inside relaxes (local damping)
// to equilibrium, and the Love-Weber stress over a whole number of lattice cells in the middle
// gives lambda + 2 mu = sigma_xx / eps_xx and lambda = sigma_yy / eps_xx. Reference, with the
// pair stiffnesses k_n = k_n,contact + kbar_n A and k_s = k_s,contact + kbar_s A:
//   lambda = (sqrt 3 / 4)(k_n - k_s), mu = (sqrt 3 / 4)(k_n + k_s),
//   E_2D = 4 mu (lambda + mu)/(lambda + 2 mu), nu_2D = lambda/(lambda + 2 mu).
// The strain is compressive so that the contacts (no tension) act together with the bonds.
// With `Bonds/type = contact` the pairs are held by contact bonds instead (PFC's contact-bond
// model: the contact springs themselves, in tension too): k_n, k_s are the contact's alone,
// and the strain may be tensile (an unbonded lattice would come apart). With
// `Bonds/type = flat joint` each pair is a flat-jointed interface (REFERENCE.md 7.2), which
// replaces the contact: under a uniform strain (no relative rotation) its elements' normal and
// shear stresses add up to k_n = E* / 2R x 2 lambda R and k_s = k_n / k* per pair, in tension too.
#include <deal.II/base/mpi.h>

#include <cmath>

#include "cases/driver/dem_parameters.h"
#include "cases/driver/output.h"
#include "cases/driver/scene.h"
#include "dem/error.h"

namespace cairn
{
  namespace
  {
    using dem::Vec2;

    class BondedLatticeScene : public Scene
    {
    public:
      void
      declare_parameters(dealii::ParameterHandler &prm) override
      {
        // Seed Table 2: E_c = 20 GPa (k_n = t E_c), k_n/k_s = 1, bond modulus 20 GPa.
        DemDefaults d = seed_table2_defaults();
        declare_dem_parameters(prm, d);
        prm.enter_subsection("Lattice");
        prm.declare_entry("columns", "40", dealii::Patterns::Integer(12), "");
        prm.declare_entry("rows", "40", dealii::Patterns::Integer(12), "even");
        prm.declare_entry("radius", "0.2", dealii::Patterns::Double(), "m");
        prm.declare_entry("density", "2700", dealii::Patterns::Double(), "kg/m^3");
        prm.declare_entry("strain",
                          "-1e-4",
                          dealii::Patterns::Double(),
                          "eps_xx imposed on the outer layers (negative: compression).");
        prm.declare_entry("ramp steps", "4000", dealii::Patterns::Integer(1), "");
        prm.declare_entry("ratio tolerance", "1e-7", dealii::Patterns::Double(), "");
        prm.declare_entry("maximum steps", "200000", dealii::Patterns::Integer(1), "");
        prm.leave_subsection();
        bonds_block().declare(prm);
      }

      void
      parse_parameters(dealii::ParameterHandler &prm) override
      {
        dem_ = parse_dem_parameters(prm);
        if (!std::holds_alternative<dem::LinearLaw>(dem_.ball_law))
          throw InputError("Contact/model: the closed form is for linear contacts");
        prm.enter_subsection("Lattice");
        nx_     = prm.get_integer("columns");
        ny_     = prm.get_integer("rows");
        R_      = prm.get_double("radius");
        rho_    = prm.get_double("density");
        strain_ = prm.get_double("strain");
        ramp_   = prm.get_integer("ramp steps");
        tol_    = prm.get_double("ratio tolerance");
        max_    = prm.get_integer("maximum steps");
        prm.leave_subsection();
        bonds_block().parse(prm);
        require_positive("Lattice/radius", R_);
        require_positive("Lattice/density", rho_);
        // Parallel bonds act beside the contacts, which carry no tension; contact bonds and
        // flat joints hold the pair in tension too.
        const bool tension = bonds_.type != BondType::parallel;
        if (tension ? !(strain_ != 0 && std::abs(strain_) < 1e-2) :
                      !(strain_ < 0 && strain_ > -1e-2))
          throw InputError(tension ?
                             "Lattice/strain: must be small and nonzero, in (-1e-2, 1e-2)" :
                             "Lattice/strain: must be a small compression in (-1e-2, 0) "
                             "(the contacts carry no tension; contact bonds and flat joints "
                             "do)");
        check_bond_settings(bonds_);
        if (ny_ % 2)
          throw InputError("Lattice/rows: must be even");
      }

      void
      run(const RunContext &ctx, Summary &summary) override
      {
        const double L = 2 * R_, h = L * std::sqrt(3.0) / 2;
        const auto  &law = std::get<dem::LinearLaw>(dem_.ball_law);
        dem::Domain  domain;
        domain.lo = Vec2(-2 * L, -2 * L);
        domain.hi = Vec2((nx_ + 2) * L, ny_ * h + 2 * L);
        dem::Simulation   sim(ctx.comm, domain, dem_.sim, dem_.ball_law, dem_.wall_law);
        const Vec2        centre(0.5 * (nx_ - 0.5) * L, 0.5 * (ny_ - 1) * h);
        const int         layers = 2;
        std::vector<char> driven;
        for (long r = 0; r < ny_; ++r)
          for (long c = 0; c < nx_; ++c)
            {
              auto       b    = dem::Simulation::make_ball(r * nx_ + c,
                                                  Vec2((c + 0.5 * (r % 2)) * L, r * h),
                                                  R_,
                                                  rho_);
              const bool edge = r < layers || r >= ny_ - layers || c < layers || c >= nx_ - layers;
              driven.push_back(edge);
              if (edge)
                b.fixity = dem::dof_all;
              sim.add_ball(b);
            }
        sim.setup();
        dem::BondStrengths unbreakable;
        unbreakable.tensile_mean = unbreakable.shear_mean = 1e300;
        const long bonds = install_bonds(sim, bonds_, unbreakable, 1e-9 * R_);

        // Ramp: the driven balls move with v_x = (eps/T)(x - x_c), then stop.
        const double T = ramp_ * sim.time_step();
        for (long id = 0; id < nx_ * ny_; ++id)
          if (driven[id])
            {
              const double x = ((id % nx_) + 0.5 * ((id / nx_) % 2)) * L;
              sim.prescribe_velocity(id, dem::dof_x, Vec2(strain_ / T * (x - centre.x()), 0));
            }
        sim.cycle(ramp_);
        for (long id = 0; id < nx_ * ny_; ++id)
          if (driven[id])
            sim.prescribe_velocity(id, dem::dof_x, Vec2::Zero());
        Progress progress(ctx.comm, dem_.progress_interval_s);
        while (sim.step() < max_)
          {
            sim.cycle(1000);
            progress.update(sim, -1);
            if (sim.diagnostics().unbalanced_ratio < tol_)
              break;
          }
        // Measurement: a whole number of cells (columns 8 .. nx-8, rows 8 .. ny-8), its edges
        // off every contact point (those sit at multiples of L/4 in x and of h/2 in y).
        const long            m = 8;
        const Vec2            lo((m + 0.1) * L, (m + 0.25) * h);
        const Vec2            hi = lo + Vec2((nx_ - 2 * m) * L, (ny_ - 2 * m) * h);
        const Eigen::Matrix2d s  = sim.average_stress(lo, hi);
        // The strain actually reached in the measured region: fit of the ball displacements.
        const auto all = sim.gather_balls();
        double     eps = 0;
        if (!all.empty())
          {
            double sx = 0, su = 0, sxx = 0, sxu = 0, n = 0;
            for (const auto &b : all)
              {
                const double x0 = ((b.id % nx_) + 0.5 * ((b.id / nx_) % 2)) * L;
                if (x0 < lo.x() || x0 > hi.x() || b.x.y() < lo.y() || b.x.y() > hi.y())
                  continue;
                const double u = b.x.x() - x0;
                sx += x0, su += u, sxx += x0 * x0, sxu += x0 * u, n += 1;
              }
            eps = (n * sxu - sx * su) / (n * sxx - sx * sx);
          }
        MPI_Bcast(&eps, 1, MPI_DOUBLE, 0, ctx.comm);
        const double l2m = s(0, 0) / eps, lam = s(1, 1) / eps;
        const double mu = 0.5 * (l2m - lam);
        const double E = 4 * mu * (lam + mu) / (lam + 2 * mu), nu = lam / (lam + 2 * mu);
        // Closed form.
        double kn = law.kn, ks = law.ks; // contact bonds: the contact springs alone
        if (bonds_.type == BondType::parallel)
          {
            const auto sec = bonds_.law.section(R_, R_);
            kn += sec.kn * sec.area;
            ks += sec.ks * sec.area;
          }
        if (bonds_.type == BondType::flat_joint)
          {
            // The interface replaces the contact: its stresses over its length 2 Rbar.
            const auto sec = bonds_.joint.section(R_, R_);
            kn             = sec.kn * 2 * sec.rbar;
            ks             = sec.ks * 2 * sec.rbar;
          }
        const double lam_ref = std::sqrt(3.0) / 4 * (kn - ks),
                     mu_ref  = std::sqrt(3.0) / 4 * (kn + ks);
        const double E_ref   = 4 * mu_ref * (lam_ref + mu_ref) / (lam_ref + 2 * mu_ref);
        const double nu_ref  = lam_ref / (lam_ref + 2 * mu_ref);
        ctx.pcout << "bonded lattice: " << sim.total_balls() << " balls, " << bonds
                  << " bonds, strain " << eps << ": E_2D " << E / 1e9 << " GPa (closed form "
                  << E_ref / 1e9 << "), nu_2D " << nu << " (" << nu_ref << ")" << std::endl;
        summary.set("balls", sim.total_balls());
        summary.set("bonds", bonds);
        summary.set("strain_measured", eps);
        summary.set("unbalanced_ratio", sim.diagnostics().unbalanced_ratio);
        summary.set("sigma_xx_Pa", s(0, 0));
        summary.set("sigma_yy_Pa", s(1, 1));
        summary.set("youngs_modulus_2d_GPa", E / 1e9);
        summary.set("youngs_modulus_2d_closed_form_GPa", E_ref / 1e9);
        summary.set("poisson_ratio_2d", nu);
        summary.set("poisson_ratio_2d_closed_form", nu_ref);
        summary.set("youngs_modulus_relative_error", std::abs(E / E_ref - 1));
        summary.set("poisson_ratio_relative_error", std::abs(nu / nu_ref - 1));
        summary.set("steps", static_cast<long>(sim.step()));
      }

    private:
      /// The bonds' stiffness only (the lattice is elastic): seed Table 2's bond modulus.
      ParameterBlock
      bonds_block()
      {
        BondDefaults d;
        d.entries         = BondDefaults::Entries::stiffness;
        d.modulus         = "20e9";
        d.stiffness_ratio = "1";
        return bond_block(bonds_, d);
      }

      DemConfig     dem_;
      BondSettings  bonds_;
      long          nx_ = 0, ny_ = 0;
      double        R_ = 0, rho_ = 0, strain_ = 0, tol_ = 0;
      std::uint64_t ramp_ = 0, max_ = 0;
    };
  } // namespace

  namespace
  {
    const SceneRegistration
      registration("bonded_lattice",
                   "elastic bonded hexagonal lattice against its closed-form E and nu",
                   make_scene<BondedLatticeScene>);
  } // namespace
} // namespace cairn
