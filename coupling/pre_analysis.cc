#include "coupling/pre_analysis.h"

#include <algorithm>
#include <cmath>

#include "fem/kirsch.h"

namespace cairn::coupling
{
  PreAnalysis
  pre_analysis(const PreAnalysisInput &in)
  {
    const double              a = in.radius;
    const fem::KirschSolution k{
      a, in.sigma1, in.sigma3, in.sigma1_angle * M_PI / 180, 1.0, in.poisson_ratio};
    const double dr = 0.05, r_end = in.reach * a;
    double       r_ci     = a;
    bool         at_reach = false;
    for (int it = 0; it < 360; ++it)
      {
        const double th = 2 * M_PI * it / 360;
        for (double r = a; r < r_end; r += dr)
          {
            const auto   s = k.polar_stress(r, th);
            const double dev =
              std::sqrt(0.25 * (s.sigma_r - s.sigma_theta) * (s.sigma_r - s.sigma_theta) +
                        s.tau_rtheta * s.tau_rtheta);
            if (2 * dev > in.level)
              {
                r_ci     = std::max(r_ci, r);
                at_reach = at_reach || r + dr >= r_end;
              }
          }
      }
    return {r_ci + in.margin, at_reach};
  }
} // namespace cairn::coupling
