// Rigid motion through the overlap coupling (REFERENCE.md 6, test 3): a
// rigid translation and a rigid rotation of the whole coupled model must give zero coupling
// force. An unstressed bonded hexagonal lattice fills a disc; its outer ring is the overlap
// band, tied to the elastic far field (traction-free box, the lattice's closed-form constants).
// Every ball is then moved rigidly: its velocity and spin are prescribed for a number of steps
// (u = c, then u = theta e_z x X about the centre, each ball spinning theta with the
// assembly), and the far field is re-solved from the band balls' new positions (one
// exchange). Reference: a rigid motion is in the kernel of the continuum's stiffness and
// strains no contact or bond, so after the exchange the anchors sit on the balls and every
// force is zero. Measured: the sum of the tie forces' magnitudes against k sum |u| (what the
// ties would pull if the far field did not follow), and the largest contact + bond force
// against k |u|_max.
#include <deal.II/base/mpi.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "cases/driver/dem_parameters.h"
#include "cases/driver/scene.h"
#include "coupling/overlap_coupling.h"
#include "dem/error.h"
#include "fem/elastic_far_field.h"

namespace cairn
{
  namespace
  {
    using dem::Vec2;

    class CouplingRigidScene : public Scene
    {
    public:
      void
      declare_parameters(dealii::ParameterHandler &prm) override
      {
        // Seed Table 2: E_c = 20 GPa (k_n = t E_c), k_n/k_s = 1, bond modulus 20 GPa.
        DemDefaults d = seed_table2_defaults();
        declare_dem_parameters(prm, d);
        prm.enter_subsection("Rigid motion");
        prm.declare_entry("radius", "0.2", dealii::Patterns::Double(), "ball radius (m)");
        prm.declare_entry("density", "2700", dealii::Patterns::Double(), "kg/m^3");
        prm.declare_entry("zone radius", "7", dealii::Patterns::Double(), "band inner radius (m)");
        prm.declare_entry("band width", "3", dealii::Patterns::Double(), "m");
        prm.declare_entry("far field width", "40", dealii::Patterns::Double(), "m");
        prm.declare_entry("translation",
                          "1e-3",
                          dealii::Patterns::Double(),
                          "|c| (m), along (0.6, -0.8)");
        prm.declare_entry("rotation",
                          "1e-6",
                          dealii::Patterns::Double(),
                          "theta (rad); small: the far field is linear, u = theta e_z x X, "
                          "and the balls' straight paths differ from the arc by theta^2 r / 2");
        prm.declare_entry("steps",
                          "100",
                          dealii::Patterns::Integer(1),
                          "steps over which each motion is applied");
        prm.declare_entry("bond modulus", "20e9", dealii::Patterns::Double(), "Ebar_c (Pa)");
        prm.declare_entry("bond stiffness ratio", "1", dealii::Patterns::Double(), "");
        prm.declare_entry("penalty factor",
                          "1",
                          dealii::Patterns::Double(),
                          "tie stiffness per ball / pair stiffness (contact + bond)");
        prm.declare_entry("pin far field corners",
                          "false",
                          dealii::Patterns::Bool(),
                          "true: the far field held at two corners as the tunnel's is (then "
                          "the pins, not the coupling, resist the motion: measures how much)");
        prm.leave_subsection();
      }

      void
      parse_parameters(dealii::ParameterHandler &prm) override
      {
        dem_ = parse_dem_parameters(prm);
        if (!std::holds_alternative<dem::LinearLaw>(dem_.ball_law))
          throw InputError("Contact/model: the far field's constants are the linear lattice's");
        prm.enter_subsection("Rigid motion");
        R_                    = prm.get_double("radius");
        rho_                  = prm.get_double("density");
        r_in_                 = prm.get_double("zone radius");
        band_                 = prm.get_double("band width");
        box_                  = prm.get_double("far field width");
        c_                    = prm.get_double("translation");
        theta_                = prm.get_double("rotation");
        steps_                = prm.get_integer("steps");
        bond_.modulus         = prm.get_double("bond modulus");
        bond_.stiffness_ratio = prm.get_double("bond stiffness ratio");
        penalty_              = prm.get_double("penalty factor");
        pin_                  = prm.get_bool("pin far field corners");
        prm.leave_subsection();
        require_positive("Rigid motion/radius", R_);
        require_positive("Rigid motion/density", rho_);
        require_positive("Rigid motion/zone radius", r_in_);
        require_positive("Rigid motion/band width", band_);
        require_positive("Rigid motion/penalty factor", penalty_);
        require_positive("Rigid motion/bond modulus", bond_.modulus);
        require_positive("Rigid motion/bond stiffness ratio", bond_.stiffness_ratio);
        if (!(box_ > 2 * (r_in_ + band_) + 4 * R_))
          throw InputError("Rigid motion/far field width: must exceed the band's diameter");
      }

      void
      run(const RunContext &ctx, Summary &summary) override
      {
        const double r_out = r_in_ + band_, L = 2 * R_;
        dem::Domain  domain;
        domain.lo = Vec2(-r_out - 4 * L, -r_out - 4 * L);
        domain.hi = -domain.lo;
        dem::Simulation   sim(ctx.comm, domain, dem_.sim, dem_.ball_law, dem_.wall_law);
        std::vector<Vec2> X = add_lattice(sim, r_out);
        sim.setup();
        dem::BondStrengths unbreakable;
        unbreakable.tensile_mean = unbreakable.shear_mean = 1e300;
        const long bonds = sim.install_bonds(bond_, unbreakable, 1e-9 * R_);

        // Closed-form constants of the bonded lattice (bonded_lattice scene, REFERENCE.md 3.3).
        const auto  &law = std::get<dem::LinearLaw>(dem_.ball_law);
        const auto   sec = bond_.section(R_, R_);
        const double kn = law.kn + sec.kn * sec.area, ks = law.ks + sec.ks * sec.area;
        const double lam = std::sqrt(3.0) / 4 * (kn - ks), mu = std::sqrt(3.0) / 4 * (kn + ks);

        coupling::OverlapParameters op;
        op.r_inner = r_in_;
        op.r_outer = r_out;
        op.penalty = penalty_ * kn;
        coupling::OverlapCoupling cpl(sim, op);

        const fem::ElasticFarFieldParameters fp = far_field(r_out, lam, mu);
        std::ostringstream                   fe_log;
        fem::ElasticFarField<2>              fe(ctx.comm, fp, fe_log);
        cpl.connect(fe); // before setup(): without pins the ties hold the far field
        fe.setup();
        fe.assemble();
        cpl.exchange();
        sim.refresh_forces(); // the rebuild the ties asked for: the step with their stiffness

        ctx.pcout << "coupling rigid motion: " << sim.total_balls() << " balls ("
                  << cpl.band_balls() << " in the band), " << bonds << " bonds, far field "
                  << fe.n_dofs() << " dofs, tie stiffness " << op.penalty << " N/m" << std::endl;

        // Both motions take steps_ steps of the step the coupled model starts with.
        const double dt = sim.time_step(), T = steps_ * dt;
        const Motion motion{ctx, sim, cpl, X, kn, T, summary};
        rigid_motion(motion, "translation", c_ * Vec2(0.6, -0.8), 0);
        // About the centre of the reference; the anchors already hold the translation.
        std::for_each(X.begin(), X.end(), [&](Vec2 &x) { x += c_ * Vec2(0.6, -0.8); });
        rigid_motion(motion, "rotation", Vec2::Zero(), theta_);
        summary.set("balls", sim.total_balls());
        summary.set("band_balls", cpl.band_balls());
        summary.set("bonds", bonds);
        summary.set("fem_dofs", static_cast<long>(fe.n_dofs()));
        summary.set("quantum_m", op.quantum);
      }

    private:
      /// What a rigid motion acts on and where it reports.
      struct Motion
      {
        const RunContext          &ctx;
        dem::Simulation           &sim;
        coupling::OverlapCoupling &cpl;
        const std::vector<Vec2>   &X;  ///< the balls' reference positions, by id
        double                     kn; ///< the pair stiffness, contact + bond
        double                     T;  ///< the motion's duration
        Summary                   &summary;
      };

      /// Phase 1: the hexagonal lattice (touching balls, no force) clipped to the disc
      /// r <= r_out; returns the balls' positions, by id.
      std::vector<Vec2>
      add_lattice(dem::Simulation &sim, double r_out) const
      {
        const double      L = 2 * R_, h = L * std::sqrt(3.0) / 2;
        std::vector<Vec2> X;
        const int         n = static_cast<int>(std::ceil(r_out / h)) + 1;
        for (int j = -n; j <= n; ++j)
          for (int i = -n - 1; i <= n + 1; ++i)
            {
              const Vec2 x((i + 0.5 * (std::abs(j) % 2)) * L, j * h);
              if (x.norm() <= r_out)
                {
                  sim.add_ball(
                    dem::Simulation::make_ball(static_cast<dem::BallId>(X.size()), x, R_, rho_));
                  X.push_back(x);
                }
            }
        return X;
      }

      /// Phase 2: the traction-free far field around the band with the lattice's lambda, mu.
      fem::ElasticFarFieldParameters
      far_field(double r_out, double lam, double mu) const
      {
        fem::ElasticFarFieldParameters fp;
        fp.hole_radius = r_in_;
        fp.band_outer  = r_out;
        fp.box_width = fp.box_height = box_;
        // The same lambda and mu in the plane-strain far field (REFERENCE.md 3.4).
        fp.youngs_modulus = mu * (3 * lam + 2 * mu) / (lam + mu);
        fp.poisson_ratio  = lam / (2 * (lam + mu));
        fp.sigma1 = fp.sigma3 = 0;
        fp.cells_around_hole =
          8 * std::max(2u, static_cast<unsigned>(std::ceil(2 * M_PI * r_in_ / (band_ / 1.5) / 8)));
        fp.solver_method = fem::SolverMethod::direct;
        fp.write_csv     = false;
        fp.validate();
        fp.pin_corners = pin_;
        return fp;
      }

      /// Phase 3: one rigid motion u(X) = a + theta e_z x X over `steps_` steps: every ball's
      /// velocity and spin prescribed (no force moves it), then one exchange; the tie and
      /// pair forces it leaves, against k |u|, in the summary under `what`.
      void
      rigid_motion(const Motion &m, const char *what, const Vec2 &a, double theta) const
      {
        const RunContext          &ctx = m.ctx;
        dem::Simulation           &sim = m.sim;
        coupling::OverlapCoupling &cpl = m.cpl;
        const std::vector<Vec2>   &X   = m.X;
        const double               kn = m.kn, T = m.T;
        Summary                   &summary = m.summary;
        // Translations prescribed (x, y fixed); the spin set and left free: no moment acts
        // on it in a rigid motion, and a ball fixed in all three dofs would drop out of the
        // critical-step estimate.
        auto set_spin = [&](double omega) {
          dem::Balls &b = sim.balls();
          for (std::size_t i = 0; i < b.n_owned; ++i)
            b.omega[i] = omega;
          sim.refresh_forces(); // the ghosts take the spins along
        };
        for (std::size_t id = 0; id < X.size(); ++id)
          {
            const Vec2 x = X[id];
            const Vec2 v = (a + theta * Vec2(-x.y(), x.x())) / T;
            sim.prescribe_velocity(static_cast<dem::BallId>(id), dem::dof_x | dem::dof_y, v);
          }
        set_spin(theta / T);
        sim.cycle(steps_);
        for (std::size_t id = 0; id < X.size(); ++id)
          sim.prescribe_velocity(static_cast<dem::BallId>(id),
                                 dem::dof_x | dem::dof_y,
                                 Vec2::Zero());
        set_spin(0);
        cpl.exchange();
        sim.refresh_forces();
        // What the ties would pull if the far field did not follow: k |u| summed over the
        // band balls (u of this motion only: the anchors followed the previous one).
        double            pull = 0, umax = 0, fmax = 0;
        const dem::Balls &b = sim.balls();
        for (std::size_t i = 0; i < b.n_owned; ++i)
          {
            const Vec2   x0 = X[b.id[i]];
            const double u  = (a + theta * Vec2(-x0.y(), x0.x())).norm();
            umax            = std::max(umax, u);
            if (b.tether_k[i] > 0)
              pull += b.tether_k[i] * u;
            fmax = std::max(fmax, b.f[i].norm());
          }
        double loc[3] = {pull, umax, fmax}, glob[3];
        MPI_Allreduce(loc, glob, 1, MPI_DOUBLE, MPI_SUM, ctx.comm);
        MPI_Allreduce(loc + 1, glob + 1, 2, MPI_DOUBLE, MPI_MAX, ctx.comm);
        const auto   t          = cpl.tie_forces();
        const double tie_ratio  = t.magnitude / glob[0];
        const double pair_ratio = glob[2] / (kn * glob[1]);
        ctx.pcout << "coupling rigid motion: " << what << " (largest |u| " << glob[1]
                  << " m): tie forces sum |f| " << t.magnitude << " N, " << tie_ratio
                  << " of k sum |u|; net tie force (" << t.sum.x() << ", " << t.sum.y()
                  << ") N, moment " << t.moment << " N m; largest contact + bond force " << glob[2]
                  << " N, " << pair_ratio << " of k |u|_max" << std::endl;
        summary.set(std::string(what) + "_tie_force_ratio", tie_ratio);
        summary.set(std::string(what) + "_pair_force_ratio", pair_ratio);
        summary.set(std::string(what) + "_net_tie_force_N", t.sum.norm());
        summary.set(std::string(what) + "_tie_moment_Nm", std::abs(t.moment));
        summary.set(std::string(what) + "_largest_displacement_m", glob[1]);
      }

      DemConfig            dem_;
      dem::ParallelBondLaw bond_;
      double R_ = 0, rho_ = 0, r_in_ = 0, band_ = 0, box_ = 0, c_ = 0, theta_ = 0, penalty_ = 0;
      std::uint64_t steps_ = 0;
      bool          pin_   = false;
    };
  } // namespace

  namespace
  {
    const SceneRegistration registration(
      "coupling_rigid",
      "rigid translation and rotation through the overlap coupling: zero coupling force",
      make_scene<CouplingRigidScene>);
  } // namespace
} // namespace cairn
