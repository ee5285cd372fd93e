// Scene "kirsch": the deal.II elastic far field around a circular
// hole, excavated in stages, compared with Kirsch's infinite-plate solution
// (REFERENCE.md 4.1). Stresses in the summary are compression positive, in
// MPa; displacements are those caused by the excavation, u_r outward positive.
//
// Reference values: Kirsch, scaled by the final relaxation factor lambda
// (linear elasticity): u = lambda u_K, sigma = sigma_0 + lambda (sigma_K -
// sigma_0). Errors at the crown (theta = 90 deg, the point (0, a)) and the
// side wall (theta = 0, (a, 0)); L2 errors over the annulus a <= r <= c a
// (Verification/annulus outer radius = c, default 5): displacement, and the
// total stress (Frobenius norm), relative to the L2 norm of the Kirsch
// displacement and of the Kirsch stress change sigma_K - sigma_0.
#include "fem/kirsch.h"

#include <deal.II/base/mpi.h>
#include <deal.II/base/timer.h>
#include <deal.II/base/utilities.h>

#include <cmath>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <stdexcept>

#include "cases/driver/scene.h"
#include "dem/error.h"
#include "fem/elastic_far_field.h"

namespace cairn
{
  namespace
  {
    using dealii::Point;
    using fem::ElasticFarField;
    using fem::ElasticFarFieldParameters;
    using fem::KirschSolution;

    constexpr double pi = 3.14159265358979323846;

    /// What one solve gives against Kirsch.
    struct KirschComparison
    {
      double           sigma_theta_crown, sigma_theta_crown_kirsch;
      double           sigma_theta_sidewall, sigma_theta_sidewall_kirsch;
      double           u_r_crown, u_r_crown_kirsch;
      double           u_r_sidewall, u_r_sidewall_kirsch;
      double           sigma_r_crown, sigma_r_sidewall; ///< Kirsch: 0
      fem::FieldErrors l2;
    };

    KirschComparison
    compare(const ElasticFarField<2>        &ff,
            const ElasticFarFieldParameters &p,
            const double                     lambda,
            const double                     annulus)
    {
      const double         a = p.hole_radius;
      const KirschSolution k{
        a, p.sigma1, p.sigma3, p.sigma1_angle * pi / 180., p.shear_modulus(), p.poisson_ratio};
      const auto sigma0 = k.far_field_stress();
      // Every rank asks for both wall points: all ranks get the values.
      const std::vector<Point<2>> pts = {Point<2>(0., a), Point<2>(a, 0.)};
      const auto                  u   = ff.evaluate_displacement(pts);
      const auto                  s   = ff.evaluate_stress(pts);
      KirschComparison            c{};
      const double                th[2] = {0.5 * pi, 0.};
      double                      sth[2], sth_k[2], ur[2], ur_k[2], sr[2];
      for (unsigned int i = 0; i < 2; ++i)
        {
          const auto sp = fem::to_polar(-s[i], th[i]); // compression positive
          const auto ks = k.polar_stress(a, th[i]);
          const auto s0 = fem::to_polar(-sigma0, th[i]);
          sth[i]        = sp.sigma_theta;
          sth_k[i]      = s0.sigma_theta + lambda * (ks.sigma_theta - s0.sigma_theta);
          sr[i]         = sp.sigma_r;
          ur[i]         = u[i][0] * std::cos(th[i]) + u[i][1] * std::sin(th[i]);
          ur_k[i]       = lambda * k.polar_displacement(a, th[i]).u_r;
        }
      c.sigma_theta_crown           = sth[0];
      c.sigma_theta_crown_kirsch    = sth_k[0];
      c.sigma_theta_sidewall        = sth[1];
      c.sigma_theta_sidewall_kirsch = sth_k[1];
      c.u_r_crown                   = ur[0];
      c.u_r_crown_kirsch            = ur_k[0];
      c.u_r_sidewall                = ur[1];
      c.u_r_sidewall_kirsch         = ur_k[1];
      c.sigma_r_crown               = sr[0];
      c.sigma_r_sidewall            = sr[1];
      c.l2 = ff.compute_errors([&](const Point<2> &x) { return lambda * k.displacement(x); },
                               [&](const Point<2> &x) {
                                 return dealii::SymmetricTensor<2, 2>(
                                   sigma0 + lambda * (k.stress(x) - sigma0));
                               },
                               [&](const Point<2> &x) { return x.norm() <= annulus * a; });
      return c;
    }

    double
    rel(const double v, const double ref)
    {
      return std::abs(v / ref - 1.);
    }

    std::vector<double>
    parse_list(const std::string &path, const std::string &text)
    {
      std::vector<double> v;
      for (const auto &s : dealii::Utilities::split_string_list(text, ','))
        {
          try
            {
              v.push_back(std::stod(s));
            }
          catch (const std::exception &)
            {
              throw InputError(path +
                               ": expected a comma-separated list of "
                               "numbers, got '" +
                               text + "'");
            }
        }
      return v;
    }

    class KirschScene : public Scene
    {
    public:
      void
      declare_parameters(dealii::ParameterHandler &prm) override
      {
        ElasticFarFieldParameters::declare(prm);
        prm.enter_subsection("Verification");
        prm.declare_entry("annulus outer radius",
                          "5",
                          dealii::Patterns::Double(),
                          "L2 errors over a <= r <= this * a");
        prm.declare_entry("re-solves",
                          "20",
                          dealii::Patterns::Integer(),
                          "Re-solves on the same matrix and preconditioner "
                          "(point-force right-hand sides) to measure solves "
                          "per second; 0: none");
        prm.declare_entry("convergence degrees",
                          "",
                          dealii::Patterns::Anything(),
                          "Comma-separated FE degrees for a global-refinement "
                          "study (e.g. 1, 2); empty: no study");
        prm.declare_entry("convergence refinements",
                          "3",
                          dealii::Patterns::Integer(),
                          "The study runs global refinements 0..this");
        prm.declare_entry("box study half widths",
                          "",
                          dealii::Patterns::Anything(),
                          "Comma-separated box half widths in units of a for a "
                          "box-size study (square boxes); empty: none");
        prm.leave_subsection();
      }

      void
      parse_parameters(dealii::ParameterHandler &prm) override
      {
        try
          {
            prm_.parse(prm);
          }
        catch (const InputError &)
          {
            throw;
          }
        catch (const std::invalid_argument &e) // fem/ cannot see InputError
          {
            throw InputError(e.what());
          }
        prm.enter_subsection("Verification");
        annulus_     = prm.get_double("annulus outer radius");
        const long n = prm.get_integer("re-solves");
        degrees_ = parse_list("Verification/convergence degrees", prm.get("convergence degrees"));
        const long r = prm.get_integer("convergence refinements");
        boxes_ = parse_list("Verification/box study half widths", prm.get("box study half widths"));
        prm.leave_subsection();
        if (!(annulus_ > 1.))
          throw InputError("Verification/annulus outer radius: must be > 1, "
                           "got " +
                           std::to_string(annulus_));
        if (n < 0)
          throw InputError("Verification/re-solves: must be >= 0, got " + std::to_string(n));
        if (r < 0 || r > 8)
          throw InputError("Verification/convergence refinements: must be in "
                           "0..8, got " +
                           std::to_string(r));
        for (const double d : degrees_)
          if (d != 1. && d != 2. && d != 3.)
            throw InputError("Verification/convergence degrees: degrees must "
                             "be 1, 2 or 3, got " +
                             std::to_string(d));
        for (const double b : boxes_)
          if (!(b > 1.2))
            throw InputError("Verification/box study half widths: must be > "
                             "1.2 (units of a), got " +
                             std::to_string(b));
        resolves_    = static_cast<unsigned int>(n);
        refinements_ = static_cast<unsigned int>(r);
      }

      void
      run(const RunContext &ctx, Summary &summary) override
      {
        const std::string dir    = ctx.output_dir.string();
        const double      lambda = prm_.final_relaxation;
        const bool        root   = dealii::Utilities::MPI::this_mpi_process(ctx.comm) == 0;

        // ---- the excavation, in stages
        ElasticFarField<2> ff(ctx.comm, prm_, std::cout);
        ff.setup();
        ff.assemble();
        ff.run_excavation(dir);
        const auto solve = ff.last_solve();
        const auto c     = compare(ff, prm_, lambda, annulus_);

        ctx.pcout << std::setprecision(6) << "kirsch: crown sigma_theta "
                  << c.sigma_theta_crown / 1e6 << " MPa (Kirsch "
                  << c.sigma_theta_crown_kirsch / 1e6 << "), side wall u_r " << c.u_r_sidewall
                  << " m (Kirsch " << c.u_r_sidewall_kirsch << ")\n"
                  << "kirsch: L2 (a..." << annulus_ << "a) relative errors: "
                  << "displacement " << c.l2.displacement / c.l2.displacement_norm << ", stress "
                  << c.l2.stress / c.l2.stress_norm << std::endl;

        summary.set("sigma_theta_crown_MPa", c.sigma_theta_crown / 1e6);
        summary.set("sigma_theta_crown_kirsch_MPa", c.sigma_theta_crown_kirsch / 1e6);
        summary.set("sigma_theta_sidewall_MPa", c.sigma_theta_sidewall / 1e6);
        summary.set("sigma_theta_sidewall_kirsch_MPa", c.sigma_theta_sidewall_kirsch / 1e6);
        summary.set("u_r_crown_m", c.u_r_crown);
        summary.set("u_r_crown_kirsch_m", c.u_r_crown_kirsch);
        summary.set("u_r_sidewall_m", c.u_r_sidewall);
        summary.set("u_r_sidewall_kirsch_m", c.u_r_sidewall_kirsch);
        summary.set("sigma_r_crown_MPa", c.sigma_r_crown / 1e6);
        summary.set("sigma_r_sidewall_MPa", c.sigma_r_sidewall / 1e6);
        summary.set("relative_error_sigma_theta_crown",
                    rel(c.sigma_theta_crown, c.sigma_theta_crown_kirsch));
        summary.set("relative_error_sigma_theta_sidewall",
                    rel(c.sigma_theta_sidewall, c.sigma_theta_sidewall_kirsch));
        summary.set("relative_error_u_r_crown", rel(c.u_r_crown, c.u_r_crown_kirsch));
        summary.set("relative_error_u_r_sidewall", rel(c.u_r_sidewall, c.u_r_sidewall_kirsch));
        summary.set("l2_error_displacement", c.l2.displacement);
        summary.set("l2_error_stress", c.l2.stress);
        summary.set("relative_error_l2_displacement", c.l2.displacement / c.l2.displacement_norm);
        summary.set("relative_error_l2_stress", c.l2.stress / c.l2.stress_norm);
        summary.set("l2_annulus_outer_radius_m", annulus_ * prm_.hole_radius);
        summary.set("dofs", static_cast<unsigned long>(ff.n_dofs()));
        summary.set("cells", ff.n_active_cells());
        summary.set("cg_iterations", solve.iterations);
        summary.set("solve_s", solve.seconds);
        summary.set("preconditioner_s", ff.preconditioner_seconds());

        // ---- re-solve path: point-force right-hand sides on the same matrix
        if (resolves_ > 0)
          {
            std::vector<Point<2>>             pts;
            std::vector<dealii::Tensor<1, 2>> f;
            if (root)
              for (unsigned int i = 0; i < 16; ++i)
                {
                  const double th = 2. * pi * i / 16.;
                  pts.emplace_back(2. * prm_.hole_radius * std::cos(th),
                                   2. * prm_.hole_radius * std::sin(th));
                  f.push_back(-1e6 * dealii::Tensor<1, 2>({std::cos(th), std::sin(th)}));
                }
            auto          x   = ff.make_rhs();
            unsigned int  its = 0;
            dealii::Timer clock;
            for (unsigned int k = 0; k < resolves_; ++k)
              {
                auto rhs = ff.make_rhs();
                for (auto &fi : f)
                  fi *= 1. + 1e-3 * k; // a different rhs each time
                ff.add_point_forces(pts, f, rhs);
                its += ff.solve(rhs, x).iterations;
              }
            const double t = clock.wall_time();
            summary.set("resolves", resolves_);
            summary.set("resolves_per_s", resolves_ / t);
            summary.set("resolve_cg_iterations_mean", static_cast<double>(its) / resolves_);
            ctx.pcout << "kirsch: " << resolves_ << " re-solves in " << t << " s: " << resolves_ / t
                      << " solves/s" << std::endl;
          }

        if (!degrees_.empty())
          convergence_study(ctx, summary);
        if (!boxes_.empty())
          box_study(ctx, summary);
      }

    private:
      void
      convergence_study(const RunContext &ctx, Summary &summary) const
      {
        std::ostringstream csv;
        csv << "degree,refinements,dofs,cells,cg_iterations,setup_s,solve_s,"
               "l2_rel_displacement,l2_rel_stress,rel_err_sigma_theta_crown,"
               "rel_err_u_r_sidewall\n";
        ctx.pcout << "kirsch: convergence study (outer boundary as in "
                     "In-situ stress/outer boundary)\n"
                  << " Q  ref      dofs  its   setup_s   solve_s   L2(u) rel   "
                     "rate   L2(sig) rel  rate\n";
        for (const double dd : degrees_)
          {
            const unsigned int  d = static_cast<unsigned int>(dd);
            std::vector<double> dofs, eu, es, ts, tp, ec, ew;
            for (unsigned int r = 0; r <= refinements_; ++r)
              {
                ElasticFarFieldParameters p = prm_;
                p.degree                    = d;
                p.global_refinements        = r;
                p.write_vtu = p.write_csv = false;
                std::ostringstream quiet;
                ElasticFarField<2> ff(ctx.comm, p, quiet);
                ff.setup();
                ff.assemble();
                const auto s = ff.solve(1.);
                const auto c = compare(ff, p, 1., annulus_);
                dofs.push_back(ff.n_dofs());
                eu.push_back(c.l2.displacement / c.l2.displacement_norm);
                es.push_back(c.l2.stress / c.l2.stress_norm);
                ts.push_back(s.seconds);
                tp.push_back(ff.preconditioner_seconds());
                ec.push_back(rel(c.sigma_theta_crown, c.sigma_theta_crown_kirsch));
                ew.push_back(rel(c.u_r_sidewall, c.u_r_sidewall_kirsch));
                const auto rate = [](const std::vector<double> &e) {
                  return e.size() < 2 ? 0. : std::log2(e[e.size() - 2] / e.back());
                };
                ctx.pcout << std::setw(2) << d << std::setw(5) << r << std::setw(10) << ff.n_dofs()
                          << std::setw(5) << s.iterations << std::setw(10) << std::setprecision(3)
                          << tp.back() << std::setw(10) << s.seconds << std::setw(12)
                          << std::setprecision(4) << eu.back() << std::setw(7)
                          << std::setprecision(3) << rate(eu) << std::setw(12)
                          << std::setprecision(4) << es.back() << std::setw(7)
                          << std::setprecision(3) << rate(es) << std::endl;
                csv << d << "," << r << "," << ff.n_dofs() << "," << ff.n_active_cells() << ","
                    << s.iterations << "," << tp.back() << "," << s.seconds << "," << eu.back()
                    << "," << es.back() << "," << ec.back() << "," << ew.back() << "\n";
              }
            const std::string q = "convergence_q" + std::to_string(d) + "_";
            summary.set(q + "dofs", dofs);
            summary.set(q + "l2_rel_displacement", eu);
            summary.set(q + "l2_rel_stress", es);
            summary.set(q + "solve_s", ts);
            summary.set(q + "setup_s", tp);
            summary.set(q + "rel_err_sigma_theta_crown", ec);
            summary.set(q + "rel_err_u_r_sidewall", ew);
            if (eu.size() >= 2)
              {
                summary.set(q + "rate_displacement", std::log2(eu[eu.size() - 2] / eu.back()));
                summary.set(q + "rate_stress", std::log2(es[es.size() - 2] / es.back()));
              }
          }
        if (dealii::Utilities::MPI::this_mpi_process(ctx.comm) == 0)
          std::ofstream(ctx.output_dir / "convergence.csv") << csv.str();
      }

      void
      box_study(const RunContext &ctx, Summary &summary) const
      {
        std::ostringstream csv;
        csv << "box_half_width_over_a,box_width_m,dofs,sigma_theta_crown_MPa,"
               "sigma_theta_crown_kirsch_MPa,u_r_crown_m,u_r_crown_kirsch_m,"
               "sigma_theta_sidewall_MPa,u_r_sidewall_m,u_r_sidewall_kirsch_m\n";
        std::vector<double> es, eu, ew;
        ctx.pcout << "kirsch: box-size study (outer boundary as in In-situ "
                     "stress/outer boundary)\n"
                  << "  R/a   width_m   err sth crown  err sth side  err u_r "
                     "crown  err u_r side\n";
        for (const double b : boxes_)
          {
            ElasticFarFieldParameters p = prm_;
            p.box_width = p.box_height = 2. * b * p.hole_radius;
            p.write_vtu = p.write_csv = false;
            std::ostringstream quiet;
            ElasticFarField<2> ff(ctx.comm, p, quiet);
            ff.setup();
            ff.assemble();
            ff.solve(1.);
            const auto c = compare(ff, p, 1., annulus_);
            es.push_back(c.sigma_theta_crown / c.sigma_theta_crown_kirsch - 1.);
            ew.push_back(c.sigma_theta_sidewall / c.sigma_theta_sidewall_kirsch - 1.);
            eu.push_back(c.u_r_crown / c.u_r_crown_kirsch - 1.);
            const double euw = c.u_r_sidewall / c.u_r_sidewall_kirsch - 1.;
            ctx.pcout << std::setw(6) << std::setprecision(4) << b << std::setw(10) << p.box_width
                      << std::setw(14) << std::setprecision(3) << 100. * es.back() << "%"
                      << std::setw(13) << 100. * ew.back() << "%" << std::setw(13)
                      << 100. * eu.back() << "%" << std::setw(13) << 100. * euw << "%" << std::endl;
            csv << b << "," << p.box_width << "," << ff.n_dofs() << "," << c.sigma_theta_crown / 1e6
                << "," << c.sigma_theta_crown_kirsch / 1e6 << "," << c.u_r_crown << ","
                << c.u_r_crown_kirsch << "," << c.sigma_theta_sidewall / 1e6 << ","
                << c.u_r_sidewall << "," << c.u_r_sidewall_kirsch << "\n";
          }
        summary.set("box_study_half_width_over_a", boxes_);
        summary.set("box_study_signed_error_sigma_theta_crown", es);
        summary.set("box_study_signed_error_sigma_theta_sidewall", ew);
        summary.set("box_study_signed_error_u_r_crown", eu);
        if (dealii::Utilities::MPI::this_mpi_process(ctx.comm) == 0)
          std::ofstream(ctx.output_dir / "box_study.csv") << csv.str();
      }

      ElasticFarFieldParameters prm_;
      double                    annulus_     = 5.;
      unsigned int              resolves_    = 20;
      unsigned int              refinements_ = 3;
      std::vector<double>       degrees_, boxes_;
    };
  } // namespace

  namespace
  {
    const SceneRegistration registration("kirsch",
                                         "elastic far field around a circular hole vs Kirsch",
                                         make_scene<KirschScene>);
  } // namespace
} // namespace cairn
