#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <type_traits>

#include "../random.h"
#include "bond.h"

namespace cairn::dem
{
  /**
   * @brief Flat-jointed contact in 2D, unit thickness (Potyondy 2012; REFERENCE.md 7.2).
   *
   * Between two grains a flat interface of length 2 Rbar, Rbar = lambda min(R_a, R_b),
   * centred at the contact point and normal to the line of centres; its faces are attached
   * to the grains and turn with them. It is split into N elements of length l = 2 Rbar / N;
   * element e spans x in [x_e - l/2, x_e + l/2], x_e = -Rbar + (e + 1/2) l, x along t.
   *
   * The closing of the interface at x (compression positive) is
   *   g(x) = delta + theta x,   delta = u - u_0,   theta = sum of (omega_b - omega_a) dt,
   * with u = R_a + R_b - |x_b - x_a| the pair's overlap and u_0 = min(u at installation, 0):
   * a pair installed across a gap is stress-free at that gap, a pair installed in contact
   * starts compressed by its overlap. The normal stress is sigma(x) = k_n g(x), k_n = E* / (R_a
   * + R_b) per unit area; an element's normal force and its moment (on b, about the
   * interface's centre) are the integrals over its length
   *   F_e = k_n int g dx,   M_e = -k_n int x g dx
   * (the sign of M as for the parallel bond: a rotation theta alone gives M = -k_n I theta
   * over the whole interface, I = (2/3) Rbar^3). Its shear force grows incrementally,
   * dF_s,e = -k_s l du_s, k_s = k_n / k*.
   *
   * A bonded element carries tension and shear. It breaks in tension when the largest
   * tensile stress along it, -k_n min(g at its two ends), reaches sigma_b; otherwise in shear
   * when |F_s,e| / l reaches c_b + sigma_n tan(phi_b), sigma_n = F_e / l (compression
   * positive). A broken (or slit: installed unbonded) element carries compression only,
   * k_n max(g, 0) integrated over its closed part, and Coulomb friction |F_s,e| <= mu F_e.
   * An element that breaks in a step is an unbonded one in that step already. A broken
   * interface under compression thus still resists relative rotation and shear through its
   * closed elements (interlocking).
   *
   * A gapped interface (Potyondy's flat-jointed material: interfaces bonded, gapped or slit;
   * PFC's fj_gap0 is the initial surface gap g_0) is installed, with probability phi_G (the
   * gapped fraction), with every element unbonded and open by its initial gap
   *   g_0 = g_r min(R_a, R_b)   (g_r the gap ratio),
   * so its closing is g(x) = delta - g_0 + theta x: it carries nothing until the faces have
   * approached by g_0 (at an end, by rotation, or over the whole interface), then compression
   * k_n max(g, 0) and Coulomb friction |F_s,e| <= mu F_e as a broken element, never tension.
   * It never held a bond, so it leaves no crack. Bonded and slit interfaces have g_0 = 0.
   *
   * The interface exists as long as it has a bonded element or an end whose faces are less
   * than g_0 further apart than at installation, g > -2 g_0 there; once every element is
   * unbonded and g(+-Rbar) <= -2 g_0 at both ends (for g_0 = 0: open, no force), the bond is gone
   * and the pair is a plain contact again (at that point the balls are apart: u <= u_0 - g_0 <= 0;
   * a gapped interface goes once its faces are g_0 further apart than at installation). Each
   * element breakage is one crack at the element's centre, as long as the element.
   *
   * Stress corrosion (Potyondy 2007, REFERENCE.md 7.3, in the form of its parallel bond,
   * dem/bond/parallel_bond.h). The law acts on a bond's size; a flat-joint element's stress
   * is k_n times its closing, set by the grains' motion, so shrinking its strength or its
   * width at fixed stress would not move any load. The analogue chosen here: a crack front
   * advancing along the element from its tensile end. A bonded element's bonded part has
   * length l_b = (1 - c) l, c = Element::corroded (0 at installation), and recedes at
   *   dl_b/dt = -beta_1 exp(beta_2 sigma / sigma_b)   while sigma > sigma_a,   0 otherwise,
   * sigma the largest tensile stress along the bonded part, -k_n min(g at its two ends),
   * sigma_b the element's tensile strength (unchanged), sigma_a the activation stress,
   * beta_1 (m/s) and beta_2 (-) the parallel bond's constants with the element's bonded
   * length in place of the bond's radius. The front starts at the element's end with the
   * smaller closing when it first corrodes (Element::tip; the end at x_e - l/2 for equal
   * closings) and stays there. The debonded part [the tip end, the front] is an unbonded
   * element's: compression only (k_n max(g, 0)), no tension; the bonded part keeps the whole
   * linear stress. The element's shear spring is its bonded part's, k_s l_b, and its shear
   * force is kept as the front advances (as the parallel bond keeps its force), so its shear
   * stress |F_s,e| / l_b rises; its shear strength is checked over l_b, c_b + sigma_n
   * tan(phi_b) with sigma_n the bonded part's normal force over l_b (the debonded part's
   * friction is left out while the element is bonded). So a corroding element in tension
   * loses the pull of its debonded part; at the next equilibrium the grains open a little,
   * the load moves to the bonded rest and its stress rises (under a pull F on one element
   * without rotation, sigma = F / l_b, the parallel bond's F / (2 Rbar)); it breaks in
   * tension when sigma reaches sigma_b, or when nothing of it is left bonded (c = 1: a
   * front that reaches the far end under a fixed opening, whose stress does not rise), in
   * the next explicit step in both cases, one crack as for any element. The corrosion
   * advances in the creep steps only (corrode(), called by dem::Simulation::advance_creep);
   * CreepParameters::maximum_radius_loss bounds the step by the fraction of an element's
   * length l that its bonded part may lose in one step (corrosion_step). beta_1 = 0 (the
   * default): no corrosion, and the kernel does exactly the arithmetic of an element
   * without it.
   *
   * Viscous elements (Viscosity::on; docs/creep.md, viscous flat joints). Each element's
   * normal and shear spring is the series spring K_m of a generalized Kelvin or Burgers chain
   * (REFERENCE.md 2) of a given shape: K_m = k_n l (normal), k_s l (shear; k_s l_b for a
   * corroded bonded element), K_k = K_m (K_k/K_m), C_k = K_k (C_k/K_k), C_m = K_m (C_m/K_m),
   * the ratios those of the contact law, so that every chain of an assembly has one shape.
   * The chain's creep displacement is uniform over the element: its normal creep closing
   * g_c (Element::gc) is subtracted from the closing, g(x) - g_c over the element (its force
   * F_e = k_n int (g - g_c) dx, its moment and its tension check accordingly), and its shear
   * creep is taken from its shear force (incremental, as a contact's). The chains advance only
   * in the creep steps (creep(), called by dem::Simulation::advance_creep, the exact update of
   * dem/creep.h at the element's force F_e, F_s,e):
   *   du_k = (F/K_k - u_k)(1 - exp(-K_k Dt/C_k)),   du_c = F Dt/C_m (Burgers),
   *   normal: g_c += du_k + du_c,   shear: F_s,e -= K_m (du_k + du_c).
   * A bonded element creeps in tension and compression; an unbonded one carries only
   * compression, so its normal chain creeps under its compression and recovers (F = 0) while
   * open, and g_c larger than the closing leaves it open (the contact chain's clamp at 0).
   * The explicit steps do not advance the chains (an error of the order of their physical
   * time over the retardation time, see docs/creep.md). An element's bending within its
   * length, k_n l^3/12 per element, stays elastic: 1/N^2 of the interface's rotational
   * stiffness (1/4 at N = 2); the rest, the elements' forces about the interface's centre,
   * creeps. Viscosity off (the default): g_c = 0, and the kernel does exactly the arithmetic
   * of an element without it.
   */
  struct FlatJointParameters
  {
    /// Elements an interface can have (Bonds/elements: 1 to max_elements).
    static constexpr int max_elements = 8;

    double modulus           = 0.0; ///< E* (Pa): k_n = E* / (R_a + R_b)
    double stiffness_ratio   = 1.0; ///< k* = k_n / k_s
    int    elements          = 2;   ///< N, 1 to max_elements
    double radius_multiplier = 1.0; ///< lambda
    double friction_angle    = 0.0; ///< phi_b of the bonded elements' shear strength (rad)
    double friction          = 0.0; ///< mu, residual friction of broken elements
    double slit_fraction     = 0.0; ///< probability that an element is installed unbonded
    double gapped_fraction   = 0.0; ///< phi_G: probability that an interface is gapped
    double gap_ratio         = 0.0; ///< g_r: a gapped interface's g_0 = g_r min(R_a, R_b)

    /// Stress corrosion of the bonded elements (see above). beta_1 = 0: none.
    using Corrosion = BondCorrosion;
    Corrosion corrosion;

    /// The shape of one direction's chains (see above): the ratios of the contact law's chain.
    struct ChainShape
    {
      double kk_over_km  = 1.0; ///< K_k/K_m (-)
      double retardation = 1.0; ///< C_k/K_k (s)
      double inv_maxwell = 0.0; ///< K_m/C_m (1/s); 0: generalized Kelvin
    };
    /// Viscous elements (see above). on = false: elastic elements.
    struct Viscosity
    {
      bool       on = false;
      ChainShape normal, shear;
    };
    Viscosity viscosity;
  };

  /// One element's state, for interfaces whose elements may corrode and creep (64 B).
  struct FlatJointElement
  {
    static constexpr bool corrodes = true; ///< holds a corrosion front (corroded, tip)
    static constexpr bool creeps   = true; ///< holds the viscous chains (gc, ukn, uks)

    double fs      = 0.0; ///< shear force on b along t (N)
    double sigma_b = 0.0; ///< tensile strength (Pa)
    double c_b     = 0.0; ///< cohesion (Pa)
    /// c: the fraction of the element's length debonded by stress corrosion (0 to 1)
    double       corroded = 0.0;
    std::uint8_t bonded   = 0;
    /// The end the corrosion front started from: -1 at x_e - l/2, +1 at x_e + l/2, 0 none.
    std::int8_t tip = 0;
    double      gc  = 0.0; ///< viscous: creep closing g_c, uniform over the element (m)
    double      ukn = 0.0; ///< viscous: the normal chain's Kelvin unit u_k (m)
    double      uks = 0.0; ///< viscous: the shear chain's Kelvin unit u_k (m)
  };

  /// One element's state, for elastic interfaces that do not corrode (32 B): the corrosion
  /// and creep fields are constants 0, so the kernel does FlatJointElement's arithmetic with
  /// them at 0 (the same numbers, bit for bit).
  struct ElasticFlatJointElement
  {
    static constexpr bool corrodes = false;
    static constexpr bool creeps   = false;

    double       fs      = 0.0; ///< shear force on b along t (N)
    double       sigma_b = 0.0; ///< tensile strength (Pa)
    double       c_b     = 0.0; ///< cohesion (Pa)
    std::uint8_t bonded  = 0;
    static constexpr double      corroded = 0.0, gc = 0.0, ukn = 0.0, uks = 0.0;
    static constexpr std::int8_t tip      = 0;
  };

  /**
   * @brief The flat-joint law (above) on a state of `Slots` elements of type ElementType.
   *
   * A bond's state is copied byte by byte (migration, relinking, checkpoints, installation),
   * so its size is fixed by its type: FlatJointLaw holds any interface (8 elements that may
   * corrode and creep, 568 B a state); the smaller layouts hold the interfaces that need less
   * (flat_joint_model, dem/bond/models.h, picks the smallest that fits a law; 120 B a state
   * for 2 elastic elements). The arithmetic is the same for every layout.
   */
  template <typename ElementType, int Slots>
  struct BasicFlatJointLaw : FlatJointParameters
  {
    static constexpr const char *name = "flat joint";
    /// The interface replaces the contact: its pair is out of the contact lists.
    static constexpr bool holds_pair = true;
    /// Element slots of a state: interfaces of at most `slots` elements.
    static constexpr int slots = Slots;
    static_assert(Slots >= 1 && Slots <= max_elements);

    using Element = ElementType;

    /// Whether the elements corrode (a layout with a corrosion front only).
    template <typename E = Element, std::enable_if_t<E::corrodes, int> = 0>
    bool
    corrodes() const
    {
      return corrosion.beta_1 > 0;
    }

    /// Whether the elements creep (a layout with the viscous chains only).
    template <typename E = Element, std::enable_if_t<E::creeps, int> = 0>
    bool
    viscous() const
    {
      return viscosity.on;
    }

    struct State
    {
      double fn = 0.0, fs = 0.0, m = 0.0; ///< the interface's force and moment on b (N, N m)
      double overlap_0 = 0.0;             ///< u_0 (m)
      double gap_0     = 0.0;             ///< g_0 (m): 0 unless the interface is gapped
      double delta     = 0.0;             ///< closing at the centre, delta - g_0, this step (m)
      double theta     = 0.0;             ///< relative rotation since installation (rad)
      std::array<Element, Slots> element{};

      int
      bonded_elements(int n) const
      {
        int k = 0;
        for (int e = 0; e < n; ++e)
          k += element[e].bonded != 0;
        return k;
      }
    };

    struct Section
    {
      double rbar;    ///< half length of the interface (m)
      double length;  ///< of an element (m)
      double kn, ks;  ///< per unit area (Pa/m)
      double tan_phi; ///< tan(phi_b)
    };

    Section
    section(double ra, double rb) const
    {
      Section s;
      s.rbar    = radius_multiplier * std::min(ra, rb);
      s.length  = 2 * s.rbar / elements;
      s.kn      = modulus / (ra + rb);
      s.ks      = s.kn / stiffness_ratio;
      s.tan_phi = std::tan(friction_angle);
      return s;
    }

    /// For the critical time step, as a parallel bond of the interface's size: k_n A + k_s A
    /// and k_n I + k_s A r^2, A = 2 Rbar, I = (2/3) Rbar^3.
    double
    translational_stiffness(const Section &s) const
    {
      return (s.kn + s.ks) * 2 * s.rbar;
    }
    double
    rotational_stiffness(const Section &s, double r) const
    {
      return s.kn * 2.0 / 3.0 * s.rbar * s.rbar * s.rbar + s.ks * 2 * s.rbar * r * r;
    }

    /// A new interface: whether it is gapped drawn first (only with phi_G > 0, so that phi_G
    /// = 0 leaves the stream as it is); a gapped one has no bonded element and its gap g_0;
    /// otherwise each element's tensile strength and cohesion drawn in turn, then whether it
    /// is slit. Stress-free at a gap, compressed by an overlap (beyond g_0 if gapped).
    State
    install(Random &rng, const BondStrengths &strengths, const BondedPair &pair) const
    {
      State st;
      st.overlap_0 = std::min(pair.overlap, 0.0);
      if (gapped_fraction > 0 && rng.uniform() < gapped_fraction)
        {
          st.gap_0 = gap_ratio * std::min(pair.ra, pair.rb);
          st.delta = pair.overlap - st.overlap_0 - st.gap_0;
          return st; // every element unbonded, no strength, no shear force
        }
      st.delta = pair.overlap - st.overlap_0;
      for (int e = 0; e < elements; ++e)
        {
          Element &el = st.element[e];
          el.sigma_b  = rng.normal_non_negative(strengths.tensile_mean, strengths.tensile_std);
          el.c_b      = rng.normal_non_negative(strengths.shear_mean, strengths.shear_std);
          el.bonded   = !(slit_fraction > 0 && rng.uniform() < slit_fraction);
        }
      return st;
    }

    /// The normal force and moment of element [x0, x0 + l] at closing g(x) = delta + theta x,
    /// bonded (the whole linear stress) or not (its compressed part only).
    struct ElementLoad
    {
      double fn, m;
    };
    static ElementLoad
    element_load(const Section &s, double x0, double delta, double theta, bool bonded)
    {
      return element_load(s, x0, s.length, delta, theta, bonded);
    }
    /// The same for a part [x0, x0 + l] of an element.
    static ElementLoad
    element_load(const Section &s, double x0, double l, double delta, double theta, bool bonded)
    {
      const double x1 = x0 + l;
      const double g0 = delta + theta * x0, g1 = delta + theta * x1;
      double       i0, i1; // int g dx and int x g dx over the loaded part
      if (bonded || (g0 >= 0 && g1 >= 0))
        {
          const double xc = x0 + 0.5 * l;
          i0              = 0.5 * (g0 + g1) * l;
          i1              = xc * i0 + theta * l * l * l / 12;
        }
      else if (g0 <= 0 && g1 <= 0)
        i0 = i1 = 0;
      else if (g0 > 0)
        {
          // closed from x0 to the zero of g: a triangle of height g0
          const double c = l * g0 / (g0 - g1);
          i0             = 0.5 * g0 * c;
          i1             = i0 * (x0 + c / 3);
        }
      else
        {
          const double c = l * g1 / (g1 - g0);
          i0             = 0.5 * g1 * c;
          i1             = i0 * (x1 - c / 3);
        }
      return {s.kn * i0, -s.kn * i1};
    }

    /// Elastic energy of element [x0, x0 + l] with shear force fs (J).
    static double
    element_energy(const Section &s, double x0, double delta, double theta, bool bonded, double fs)
    {
      return element_energy(s, x0, s.length, delta, theta, bonded, fs);
    }
    /// The same for a part [x0, x0 + l] of an element whose shear spring is k_s l.
    static double
    element_energy(const Section &s,
                   double         x0,
                   double         l,
                   double         delta,
                   double         theta,
                   bool           bonded,
                   double         fs)
    {
      const double x1 = x0 + l;
      double       g0 = delta + theta * x0, g1 = delta + theta * x1;
      double       len = l;
      if (!bonded)
        {
          if (g0 <= 0 && g1 <= 0)
            len = 0;
          else if (g0 < 0)
            {
              len *= g1 / (g1 - g0);
              g0 = 0;
            }
          else if (g1 < 0)
            {
              len *= g0 / (g0 - g1);
              g1 = 0;
            }
        }
      // 1/2 k_n int g^2 dx of a linear g, plus the shear spring's
      const double normal = 0.5 * s.kn * len * (g0 * g0 + g0 * g1 + g1 * g1) / 3;
      return normal + (s.ks > 0 ? 0.5 * fs * fs / (s.ks * l) : 0.0);
    }

    /**
     * The bond loop's kernel: advances the interface by one step; reports a crack for each
     * element that breaks (at its centre, as long as the element, with the energy its
     * breakage releases); returns true when the interface is gone (every element broken,
     * both ends open).
     */
    template <typename Report>
    bool
    step(const Section &s, const BondMotion &mo, State &st, Report &&report) const
    {
      st.theta += mo.dtheta;
      st.delta  = mo.overlap - st.overlap_0 - st.gap_0;
      double fn = 0, fs = 0, m = 0;
      bool   any_bonded = false;
      for (int e = 0; e < elements; ++e)
        {
          Element     &el    = st.element[e];
          const double x0    = -s.rbar + e * s.length;
          const double trial = el.fs - s.ks * s.length * mo.du_s;
          if (el.bonded && el.corroded > 0)
            {
              if (corroded_step(s, x0, mo, st, el, fn, fs, m, report))
                any_bonded = true;
              continue;
            }
          if (el.bonded)
            {
              const double      d    = st.delta - el.gc; // the element's closing at x = 0
              const ElementLoad load = element_load(s, x0, d, st.theta, true);
              const double g_min = std::min(d + st.theta * x0, d + st.theta * (x0 + s.length));
              BondFailure f = BondFailure::none;
              if (-s.kn * g_min >= el.sigma_b)
                f = BondFailure::tension;
              else if (std::abs(trial) / s.length >= el.c_b + load.fn / s.length * s.tan_phi)
                f = BondFailure::shear;
              if (f == BondFailure::none)
                {
                  el.fs = trial;
                  fn += load.fn;
                  fs += trial;
                  m += load.m;
                  any_bonded = true;
                  continue;
                }
              const double before = element_energy(s, x0, d, st.theta, true, trial);
              el.bonded           = 0;
              const double after  = unbonded(s, x0, st, el, trial, fn, fs, m);
              report(BondBreak{f, x0 + 0.5 * s.length, s.length, before - after});
              continue;
            }
          unbonded(s, x0, st, el, trial, fn, fs, m);
        }
      st.fn              = fn;
      st.fs              = fs;
      st.m               = m;
      const double limit = -2 * st.gap_0;
      bool         open =
        st.delta - st.theta * s.rbar <= limit && st.delta + st.theta * s.rbar <= limit;
      // Viscous elements: also each element's own closing at both its ends (an element that
      // crept open under tension still touches while g - g_c > limit).
      if (open && creeping())
        for (int e = 0; e < elements && open; ++e)
          {
            const double d = st.delta - st.element[e].gc, x0 = -s.rbar + e * s.length;
            open = d + st.theta * x0 <= limit && d + st.theta * (x0 + s.length) <= limit;
          }
      return !any_bonded && open;
    }

    /// Normal stiffness of the contact the pair is again in the step the interface is gone:
    /// none (it goes only when open, the balls apart).
    double
    released_normal_stiffness() const
    {
      return 0.0;
    }

    /// Elastic energy stored in the interface (J).
    double
    stored_energy(double ra, double rb, const State &st) const
    {
      const Section s      = section(ra, rb);
      double        energy = 0;
      for (int e = 0; e < elements; ++e)
        {
          const Element &el = st.element[e];
          const double   x0 = -s.rbar + e * s.length;
          if (el.bonded && el.corroded > 0)
            energy += corroded_energy(s, x0, st, el, el.fs);
          else
            energy += element_energy(s, x0, st.delta - el.gc, st.theta, el.bonded != 0, el.fs);
          if (creeping()) // the Kelvin springs, 1/2 K_k u_k^2
            energy += 0.5 * viscosity.normal.kk_over_km * s.kn * s.length * el.ukn * el.ukn +
                      0.5 * viscosity.shear.kk_over_km * shear_spring(s, el) * el.uks * el.uks;
        }
      return energy;
    }

    /// The rate -dl_b/dt of element el's bonded part (m/s): beta_1 exp(beta_2 sigma /
    /// sigma_b) while its largest tensile stress sigma is above the activation stress, else 0.
    double
    corrosion_rate(const Section &s, const State &st, int e) const
    {
      const Element &el = st.element[e];
      if (!corrodes() || !el.bonded || el.corroded >= 1)
        return 0.0;
      const double sigma = -s.kn * bonded_part(s, -s.rbar + e * s.length, st, el).g_min;
      if (!(sigma > corrosion.activation_stress))
        return 0.0;
      return corrosion.beta_1 * std::exp(corrosion.beta_2 * sigma / el.sigma_b);
    }

    /// The longest creep step in which no element's bonded part loses more than `fraction`
    /// of the element's length at its present rate (Simulation::max_corrosion_step);
    /// HUGE_VAL if none corrodes.
    double
    corrosion_step(const Section &s, const State &st, double fraction) const
    {
      double dt = HUGE_VAL;
      for (int e = 0; e < elements; ++e)
        {
          const double rate = corrosion_rate(s, st, e);
          if (rate > 0)
            dt = std::min(dt, fraction * s.length / rate);
        }
      return dt;
    }

    /// The elements that corrode at their present stress (Simulation::corroding_bonds).
    int
    corroding(const Section &s, const State &st) const
    {
      int k = 0;
      for (int e = 0; e < elements; ++e)
        k += corrosion_rate(s, st, e) > 0;
      return k;
    }

    /**
     * Stress corrosion over dt at the interface's present closing (held over the step: one
     * explicit Euler step of each bonded part, l_b -= rate dt, at most to 0); a front starts
     * at the element's end with the smaller closing. The section does not change. Returns
     * the largest loss, as a fraction of an element's length.
     */
    double
    corrode(double, double, double dt, const Section &s, State &st) const
    {
      double most = 0;
      for (int e = 0; e < elements; ++e)
        {
          const double rate = corrosion_rate(s, st, e);
          if (!(rate > 0))
            continue;
          Element &el = st.element[e];
          if (el.tip == 0)
            {
              const double x0 = -s.rbar + e * s.length;
              el.tip = st.delta + st.theta * x0 <= st.delta + st.theta * (x0 + s.length) ? -1 : 1;
            }
          const double loss = std::min(rate * dt / s.length, 1 - el.corroded);
          el.corroded       = loss < 1 - el.corroded ? el.corroded + loss : 1.0;
          most              = std::max(most, loss);
        }
      return most;
    }

    /// Constants of a creep step Dt for the elements' chains (one exp per direction and
    /// step: every element has the same shape).
    struct CreepStep
    {
      double relax_n = 0.0, relax_s = 0.0; ///< 1 - exp(-K_k Dt/C_k)
      double flow_n = 0.0, flow_s = 0.0;   ///< K_m Dt/C_m (0: generalized Kelvin)
    };
    CreepStep
    creep_step(double dt) const
    {
      const ChainShape &n = viscosity.normal, &t = viscosity.shear;
      return {-std::expm1(-dt / n.retardation),
              -std::expm1(-dt / t.retardation),
              dt * n.inv_maxwell,
              dt * t.inv_maxwell};
    }

    /// The normal force F_e of element e in state st (N, compression positive).
    double
    element_force(const Section &s, const State &st, int e) const
    {
      const Element &el = st.element[e];
      const double   x0 = -s.rbar + e * s.length, d = st.delta - el.gc;
      if (el.bonded && el.corroded > 0)
        {
          const Part p = bonded_part(s, x0, st, el);
          return (p.length > 0 ? element_load(s, p.x0, p.length, d, st.theta, true).fn : 0.0) +
                 element_load(s, p.debonded_x0, p.debonded_length, d, st.theta, false).fn;
        }
      return element_load(s, x0, d, st.theta, el.bonded != 0).fn;
    }

    /// An element's shear spring, its shear chain's K_m: k_s l (k_s l_b while a corroded
    /// element is bonded).
    static double
    shear_spring(const Section &s, const Element &el)
    {
      return s.ks * (el.bonded && el.corroded > 0 ? (1 - el.corroded) * s.length : s.length);
    }

    /// What an element's chains do in a creep step at constant force: the Kelvin units'
    /// increments, the creep displacements du_k + du_c and the forces they take from the
    /// series springs, K_m (du_k + du_c).
    struct ElementCreep
    {
      double dukn = 0.0, duks = 0.0;
      double dn = 0.0, ds = 0.0;
      double loss_n = 0.0, loss_s = 0.0;
    };
    ElementCreep
    element_creep(const CreepStep &c, const Section &s, const Element &el, double fn) const
    {
      ElementCreep r;
      const double kmn = s.kn * s.length;
      r.dukn           = (fn / (kmn * viscosity.normal.kk_over_km) - el.ukn) * c.relax_n;
      r.dn             = r.dukn + fn / kmn * c.flow_n;
      r.loss_n         = kmn * r.dn;
      const double kms = shear_spring(s, el);
      if (kms > 0)
        {
          r.duks   = (el.fs / (kms * viscosity.shear.kk_over_km) - el.uks) * c.relax_s;
          r.ds     = r.duks + el.fs / kms * c.flow_s;
          r.loss_s = kms * r.ds;
        }
      return r;
    }

    /**
     * The creep of the elements over a creep step (steps 1 and 2 of dem/creep.h): each
     * element's chains advance exactly at the forces of state `at` (the state at the start
     * of the step: st itself, or st before corrode() changed it), g_c and u_k by their
     * increments, the shear force by -K_m (du_k + du_c). The interface's sums fn, fs, m stay
     * those of the last step until the next.
     */
    void
    creep(const CreepStep &c, const Section &s, State &st, const State &at) const
    {
      for (int e = 0; e < elements; ++e)
        {
          const Element     &a  = at.element[e];
          const ElementCreep r  = element_creep(c, s, a, element_force(s, at, e));
          Element           &el = st.element[e];
          el.ukn                = a.ukn + r.dukn;
          el.gc                 = a.gc + r.dn;
          el.uks                = a.uks + r.duks;
          el.fs                 = a.fs - r.loss_s;
        }
    }

    /// The elements at rest at the forces they carry: each chain's Kelvin unit at F/K_k,
    /// g_c and the forces unchanged (dem/creep.h, settle_contact).
    void
    settle(const Section &s, State &st) const
    {
      for (int e = 0; e < elements; ++e)
        {
          Element     &el = st.element[e];
          const double fn = element_force(s, st, e);
          el.ukn          = fn / (s.kn * s.length * viscosity.normal.kk_over_km);
          const double ks = shear_spring(s, el);
          el.uks          = ks > 0 ? el.fs / (ks * viscosity.shear.kk_over_km) : 0.0;
        }
    }

  private:
    /// viscous() of any layout: false for a layout without the chains.
    bool
    creeping() const
    {
      return Element::creeps && viscosity.on;
    }

    /// The bonded part [x0, x0 + length] of a corroded element (its debonded part is the
    /// rest of the element, at the tip's end) and its smallest closing.
    struct Part
    {
      double x0, length, g_min;
      double debonded_x0, debonded_length;
    };
    static Part
    bonded_part(const Section &s, double x0, const State &st, const Element &el)
    {
      Part p;
      p.length          = (1 - el.corroded) * s.length;
      p.debonded_length = s.length - p.length;
      p.x0              = el.tip < 0 ? x0 + p.debonded_length : x0;
      p.debonded_x0     = el.tip < 0 ? x0 : x0 + p.length;
      const double d = st.delta - el.gc;
      p.g_min        = std::min(d + st.theta * p.x0, d + st.theta * (p.x0 + p.length));
      return p;
    }

    /// Elastic energy of a corroded bonded element with shear force fs (J).
    static double
    corroded_energy(const Section &s, double x0, const State &st, const Element &el, double fs)
    {
      const Part   p = bonded_part(s, x0, st, el);
      const double d = st.delta - el.gc;
      return (p.length > 0 ? element_energy(s, p.x0, p.length, d, st.theta, true, fs) : 0.0) +
             element_energy(s, p.debonded_x0, p.debonded_length, d, st.theta, false, 0.0);
    }

    /// One step of a bonded element that has corroded (c > 0): adds its load to the sums;
    /// reports its crack if it breaks (then it is an unbonded element in this step already);
    /// returns whether it is still bonded.
    template <typename Report>
    bool
    corroded_step(const Section    &s,
                  double            x0,
                  const BondMotion &mo,
                  State            &st,
                  Element          &el,
                  double           &fn,
                  double           &fs,
                  double           &m,
                  Report          &&report) const
    {
      const Part        p     = bonded_part(s, x0, st, el);
      const double      d     = st.delta - el.gc;
      const double      trial = el.fs - s.ks * p.length * mo.du_s;
      const ElementLoad bond =
        p.length > 0 ? element_load(s, p.x0, p.length, d, st.theta, true) : ElementLoad{0.0, 0.0};
      const ElementLoad rest = element_load(s, p.debonded_x0, p.debonded_length, d, st.theta, false);
      BondFailure f = BondFailure::none;
      if (!(p.length > 0) || -s.kn * p.g_min >= el.sigma_b)
        f = BondFailure::tension;
      else if (std::abs(trial) / p.length >= el.c_b + bond.fn / p.length * s.tan_phi)
        f = BondFailure::shear;
      if (f == BondFailure::none)
        {
          el.fs = trial;
          fn += bond.fn + rest.fn;
          fs += trial;
          m += bond.m + rest.m;
          return true;
        }
      const double before = corroded_energy(s, x0, st, el, trial);
      el.bonded           = 0;
      // The shear increment of the whole element from here on (an unbonded element's).
      const double after = unbonded(s, x0, st, el, el.fs - s.ks * s.length * mo.du_s, fn, fs, m);
      report(BondBreak{f, x0 + 0.5 * s.length, s.length, before - after});
      return false;
    }

    /// An unbonded element: compression only, Coulomb friction; adds its load to the sums
    /// and returns its energy.
    double
    unbonded(const Section &s,
             double         x0,
             const State   &st,
             Element       &el,
             double         trial,
             double        &fn,
             double        &fs,
             double        &m) const
    {
      const double      d    = st.delta - el.gc;
      const ElementLoad load = element_load(s, x0, d, st.theta, false);
      const double      cap  = friction * load.fn;
      el.fs                  = std::abs(trial) > cap ? std::copysign(cap, trial) : trial;
      fn += load.fn;
      fs += el.fs;
      m += load.m;
      return element_energy(s, x0, d, st.theta, false, el.fs);
    }
  };

  /// Interfaces of up to 8 elements that may corrode and creep: the layout of any flat joint.
  using FlatJointLaw = BasicFlatJointLaw<FlatJointElement, FlatJointParameters::max_elements>;
  /// Interfaces of up to 2 elements that may corrode and creep (184 B a state).
  using FlatJointLaw2 = BasicFlatJointLaw<FlatJointElement, 2>;
  /// Elastic interfaces that do not corrode, up to 8 elements (312 B a state).
  using ElasticFlatJointLaw =
    BasicFlatJointLaw<ElasticFlatJointElement, FlatJointParameters::max_elements>;
  /// Elastic interfaces that do not corrode, up to 2 elements (120 B a state).
  using ElasticFlatJointLaw2 = BasicFlatJointLaw<ElasticFlatJointElement, 2>;

  static_assert(sizeof(FlatJointLaw::State) == 568 && sizeof(FlatJointLaw2::State) == 184 &&
                  sizeof(ElasticFlatJointLaw::State) == 312 &&
                  sizeof(ElasticFlatJointLaw2::State) == 120,
                "the state sizes the comments and docs/benchmarks.md give");

  /// Law `law` on the state layout of To (the parameters copied; To's slots must hold
  /// law.elements, and To's element type its corrosion and viscosity).
  template <typename To>
  To
  with_layout(const FlatJointParameters &law)
  {
    To to;
    static_cast<FlatJointParameters &>(to) = law;
    return to;
  }
} // namespace cairn::dem
