#include "coupling/far_fields.h"

#include <deal.II/base/point.h>
#include <deal.II/base/symmetric_tensor.h>
#include <deal.II/base/tensor.h>

#include <algorithm>
#include <cmath>

#include "dem/error.h"

namespace cairn::coupling
{
  using dem::Vec2;

  void
  FarFieldOptions::declare(dealii::ParameterHandler &prm)
  {
    prm.declare_entry("far field width",
                      "260",
                      dealii::Patterns::Double(),
                      "Side of the far-field box (m); 20 a by default.");
    prm.declare_entry("far field",
                      "coupled",
                      dealii::Patterns::Selection("coupled|none"),
                      "coupled: the particle zone tied to the elastic far field; none: a full "
                      "particle model of the whole far-field box (the seed's 70 m box), its "
                      "outer two layers of balls held at the in-situ displacement (boundary "
                      "balls, PFC's fixed boundary).");
    prm.declare_entry(
      "far field cells around",
      "0",
      dealii::Patterns::Integer(0),
      "Cells around the band's inner circle; 0 = cells of about band width / 1.5 (the "
      "patch test does not change with finer ones).");
    prm.declare_entry("far field degree", "2", dealii::Patterns::Integer(1, 2), "");
    prm.declare_entry("far field solver",
                      "direct",
                      dealii::Patterns::Selection("direct|cg amg"),
                      "direct: MUMPS Cholesky, factorized once and kept for every exchange "
                      "(the default: the far fields of the tunnel have 1e4-1e5 dofs); cg amg: "
                      "CG with BoomerAMG, for far fields too large to factorize.");
    prm.declare_entry("far field max iterations",
                      "5000",
                      dealii::Patterns::Integer(1),
                      "CG iteration limit (cg amg); a solve that does not converge stops the "
                      "run with the step and the last checkpoint.");
    prm.declare_entry("penalty factor",
                      "1",
                      dealii::Patterns::Double(),
                      "Tie stiffness per ball / pair stiffness (contact + bond).");
    prm.declare_entry("youngs modulus",
                      "0",
                      dealii::Patterns::Double(),
                      "Far-field E (Pa); 0 = measured on the particle zone.");
    prm.declare_entry("poisson ratio",
                      "0",
                      dealii::Patterns::Double(),
                      "Far-field nu; used only with a given Young's modulus.");
  }

  void
  FarFieldOptions::parse(const dealii::ParameterHandler &prm, const std::string &sec)
  {
    section        = sec;
    width          = prm.get_double("far field width");
    coupled        = prm.get("far field") == "coupled";
    cells_around   = prm.get_integer("far field cells around");
    degree         = prm.get_integer("far field degree");
    cg_amg         = prm.get("far field solver") == "cg amg";
    max_iterations = prm.get_integer("far field max iterations");
    penalty_factor = prm.get_double("penalty factor");
    youngs_modulus = prm.get_double("youngs modulus");
    poisson_ratio  = prm.get_double("poisson ratio");
  }

  void
  FarFieldOptions::check() const
  {
    require_positive(section + "/penalty factor", penalty_factor);
    require_non_negative(section + "/youngs modulus", youngs_modulus);
    if (youngs_modulus > 0 && !(poisson_ratio > -1 && poisson_ratio < 0.5))
      throw InputError(section + "/poisson ratio: must be in (-1, 0.5)");
  }

  FarFields::FarFields(MPI_Comm               comm,
                       const FarFieldOptions &options,
                       const FarFieldSetting &setting,
                       const Lame            &measured)
    : comm_(comm)
    , options_(options)
    , setting_(setting)
  {
    const bool full = !options.coupled;
    fp_.hole_radius = full ? setting.opening_radius : setting.r_inner; // full: the predictor's
    fp_.band_outer  = full ? 0 : setting.r_outer;
    fp_.box_width = fp_.box_height = options.width;
    fp_.youngs_modulus = options.youngs_modulus > 0 ? options.youngs_modulus : measured.E();
    fp_.poisson_ratio  = options.youngs_modulus > 0 ? options.poisson_ratio : measured.nu();
    fp_.sigma1         = setting.sigma1;
    fp_.sigma3         = setting.sigma3;
    fp_.sigma1_angle   = setting.sigma1_angle;
    fp_.degree         = options.degree;
    // Cells of about band width / 1.5 around the band's inner circle, a multiple of 8.
    fp_.cells_around_hole =
      options.cells_around > 0 ?
        options.cells_around :
        8 * std::max(2u,
                     static_cast<unsigned>(
                       std::ceil(2 * M_PI * setting.r_inner / (setting.band_width / 1.5) / 8)));
    fp_.solver_method  = options.cg_amg ? fem::SolverMethod::cg_amg : fem::SolverMethod::direct;
    fp_.max_iterations = options.max_iterations;
    fp_.parameter_names.method         = options.section + "/far field solver";
    fp_.parameter_names.max_iterations = options.section + "/far field max iterations";
    fp_.write_csv                      = false;
    fp_.validate();
  }

  fem::ElasticFarFieldParameters
  FarFields::coarse_parameters() const
  {
    fem::ElasticFarFieldParameters cp = fp_;
    cp.hole_radius                    = std::min(1.0, 0.25 * setting_.opening_radius);
    cp.band_outer                     = 0;
    cp.cells_around_hole              = 32;
    cp.remove_rigid_motion            = false;
    return cp;
  }

  fem::ElasticFarFieldParameters
  FarFields::predictor_parameters() const
  {
    const double                   a  = setting_.opening_radius;
    fem::ElasticFarFieldParameters pp = fp_;
    pp.hole_radius                    = a;
    pp.band_outer                     = 0;
    pp.remove_rigid_motion            = false;
    if (!options_.coupled) // the boundary balls hold the box: the predictor's box on rollers
      pp.outer_boundary = fem::OuterBoundary::rollers;
    // Cells of about 1 m around the opening, a multiple of 8, at least 32.
    pp.cells_around_hole =
      8 * std::max(4u, static_cast<unsigned>(std::ceil(2 * M_PI * a / 1.0 / 8)));
    return pp;
  }

  void
  FarFields::tie(OverlapCoupling &cpl)
  {
    if (!options_.coupled)
      return;
    // Not pinned: the ties hold the far field (springs set before setup()), so a rigid motion
    // of the zone carries the far field along without force (coupling_rigid).
    fem::ElasticFarFieldParameters tied = fp_;
    tied.pin_corners                    = false;
    tied_ = std::make_unique<fem::ElasticFarField<2>>(comm_, tied, tied_log_);
    cpl.connect(*tied_);
    tied_->setup();
    tied_->assemble();
  }

  void
  FarFields::build_coarse()
  {
    coarse_ = std::make_unique<fem::ElasticFarField<2>>(comm_, coarse_parameters(), coarse_log_);
    coarse_->setup();
    coarse_->assemble();
  }

  void
  FarFields::build_predictor()
  {
    predictor_ =
      std::make_unique<fem::ElasticFarField<2>>(comm_, predictor_parameters(), predictor_log_);
    predictor_->setup();
    predictor_->assemble();
  }

  BandStress
  FarFields::band_stress(const Mat2 &sigma0) const
  {
    const bool                    root = dealii::Utilities::MPI::this_mpi_process(comm_) == 0;
    const double                  r_in = setting_.r_inner, r_out = setting_.r_outer;
    std::vector<dealii::Point<2>> points;
    std::vector<double>           w;
    if (root && tied_)
      for (int i = 0; i < 6; ++i)
        for (int k = 0; k < 96; ++k)
          {
            const double r = r_in + (i + 0.5) / 6 * (r_out - r_in), th = 2 * M_PI * (k + 0.5) / 96;
            points.emplace_back(r * std::cos(th), r * std::sin(th));
            w.push_back(r); // area weight r dr dtheta
          }
    const auto stress =
      tied_ ? tied_->evaluate_stress(points) : std::vector<dealii::SymmetricTensor<2, 2>>();
    BandStress b;
    double     wsum = 0;
    Mat2       mean = Mat2::Zero();
    for (std::size_t p = 0; p < stress.size(); ++p)
      {
        Mat2 m;
        m << stress[p][0][0], stress[p][0][1], stress[p][1][0], stress[p][1][1];
        b.scatter = std::max(b.scatter, relative_error(m, sigma0));
        mean += w[p] * m;
        wsum += w[p];
      }
    b.mean_error = wsum > 0 ? relative_error(mean / wsum, sigma0) : 0;
    MPI_Bcast(&b.mean_error, 1, MPI_DOUBLE, 0, comm_);
    MPI_Bcast(&b.scatter, 1, MPI_DOUBLE, 0, comm_);
    return b;
  }

  std::vector<Vec2>
  FarFields::predictor_response(const std::vector<Vec2> &points,
                                const std::vector<Vec2> &forces,
                                const std::vector<Vec2> &at)
  {
    std::vector<dealii::Point<2>>     fp, ap;
    std::vector<dealii::Tensor<1, 2>> ff;
    for (std::size_t k = 0; k < points.size(); ++k)
      {
        fp.emplace_back(points[k].x(), points[k].y());
        dealii::Tensor<1, 2> f;
        f[0] = forces[k].x();
        f[1] = forces[k].y();
        ff.push_back(f);
      }
    for (const Vec2 &x : at)
      ap.emplace_back(x.x(), x.y());
    fem::ElasticFarField<2> &model = *predictor_;
    fem::LA::MPI::Vector     rhs = model.make_rhs(), x = model.make_rhs();
    model.add_point_forces(fp, ff, rhs);
    model.solve(rhs, x);
    model.set_solution(x);
    const auto        u = model.evaluate_displacement(ap);
    std::vector<Vec2> out;
    for (const auto &v : u)
      out.emplace_back(v[0], v[1]);
    return out;
  }
} // namespace cairn::coupling
