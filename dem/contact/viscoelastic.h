#pragma once

#include <cmath>
#include <limits>
#include <string>
#include <type_traits>

#include "../error.h"
#include "kinematics.h"

namespace cairn::dem
{
  /**
   * @brief Time integrator of the viscoelastic units (chosen once, from the `.prm` file).
   *
   * - trapezoidal: Crank-Nicolson, REFERENCE.md 2.1 (the seed paper's scheme, Eq. 21, corrected
   *   for K_k != K_m). Second order, A-stable, not L-stable: for dt >> tau the fast mode flips
   *   sign every step and decays only slowly.
   * - exponential: exact update for a displacement that is linear over the step (REFERENCE.md
   *   2.3; the Burgers version is derived below). Exact for the relaxation at any dt, L-stable.
   */
  enum class ViscoelasticIntegrator
  {
    trapezoidal,
    exponential
  };

  namespace viscoelastic_detail
  {
    /// phi1(z) = (e^z - 1)/z, phi1(0) = 1 (z <= 0 here). expm1 keeps it accurate near 0.
    inline double
    phi1(double z)
    {
      return z == 0.0 ? 1.0 : std::expm1(z) / z;
    }

    /// phi2(z) = (e^z - 1 - z)/z^2, phi2(0) = 1/2; Taylor series near 0 (truncation < 1e-14).
    inline double
    phi2(double z)
    {
      if (std::abs(z) < 1e-2)
        return 0.5 + z * (1.0 / 6 + z * (1.0 / 24 + z * (1.0 / 120 + z / 720)));
      return (std::expm1(z) - z) / (z * z);
    }

    inline void
    require(bool ok, const std::string &name, double value, const char *what)
    {
      if (!ok)
        throw InputError(name + ": must be " + what + ", got " + std::to_string(value));
    }
  } // namespace viscoelastic_detail

  /**
   * @brief One scalar viscoelastic chain, REFERENCE.md 2: spring K_m in series with a Kelvin
   * unit (K_k parallel to C_k) and, for Burgers, a dashpot C_m in series.
   *
   * Variables of the chain (State): f the force it carries (compression / resisting force
   * positive), u_k the Kelvin unit's displacement, u_c the Burgers dashpot's displacement. The
   * chain's end sits at u_end = u_k + u_c + f/K_m (the series spring carries f = K_m u_m).
   * Generalized Kelvin is C_m -> infinity (inv_cm = 0, u_c stays 0).
   *
   * Two kinds of step, both for either integrator:
   * - advance_displacement(du): the chain end moves by du, linearly in time over the step
   *   (the chain is attached to the bodies);
   * - advance_force(f1): the chain carries a prescribed force, linear in time from f to f1
   *   (used for the no-tension clamp, f1 = 0, and the Coulomb cap, f1 = +-mu F_n).
   */
  struct ViscoelasticUnit
  {
    /// History of one direction of one contact.
    struct State
    {
      double f  = 0.0; ///< force carried by the chain (N)
      double uk = 0.0; ///< displacement of the Kelvin unit (m)
      double uc = 0.0; ///< displacement of the Burgers dashpot C_m (m); 0 for Kelvin
    };

    /// Coefficients of one step size and one integrator (computed once per dt, not per contact).
    struct Step
    {
      double                 dt         = -1.0;
      ViscoelasticIntegrator integrator = ViscoelasticIntegrator::exponential;
      // trapezoidal, REFERENCE.md 2.1
      double b_over_a     = 0.0; ///< B/A
      double one_minus_ba = 0.0; ///< 1 - B/A = K_k dt/(C_k A)
      double hc           = 0.0; ///< dt/(2 C_k A)
      double hm           = 0.0; ///< dt/(2 C_m)
      double x            = 0.0; ///< X = dt/(2 C_k A) + dt/(2 C_m)
      double inv_den      = 0.0; ///< 1/(X + 1/K_m)
      double flex_minus_x = 0.0; ///< 1/K_m - X
      // exponential, Kelvin (REFERENCE.md 2.3)
      double e   = 0.0; ///< E = exp(-lambda dt), lambda = (K_k+K_m)/C_k
      double phi = 0.0; ///< phi1(-lambda dt) = (1-E)/(lambda dt)
      double r   = 0.0; ///< K_m/(K_m+K_k)
      // exponential, Burgers: P = exp(-M dt), w = phi1(-M dt) e2 (see advance_displacement)
      double p11 = 0.0, p12 = 0.0, p21 = 0.0, p22 = 0.0, w1 = 0.0, w2 = 0.0;
      // exponential, prescribed force (Kelvin unit alone, rate alpha = K_k/C_k)
      double ek = 0.0; ///< exp(-alpha dt)
      double c1 = 0.0; ///< dt phi1(-alpha dt)/C_k
      double c2 = 0.0; ///< dt phi2(-alpha dt)/C_k
    };

    double km     = 0.0; ///< series ("Maxwell") spring K_m (N/m)
    double kk     = 0.0; ///< Kelvin spring K_k (N/m)
    double ck     = 0.0; ///< Kelvin dashpot C_k (N s/m)
    double inv_cm = 0.0; ///< 1/C_m of the Burgers dashpot (m/(N s)); 0 = generalized Kelvin

    /// Generalized Kelvin chain (checks the constants; `name` prefixes the error message).
    static ViscoelasticUnit
    kelvin(double km, double kk, double ck, const std::string &name = "Kelvin")
    {
      using viscoelastic_detail::require;
      require(km > 0, name + "/K_m", km, "positive");
      require(kk > 0, name + "/K_k", kk, "positive");
      require(ck > 0, name + "/C_k", ck, "positive");
      return {km, kk, ck, 0.0};
    }

    /// Burgers chain; cm = infinity gives the generalized Kelvin chain.
    static ViscoelasticUnit
    burgers(double km, double kk, double ck, double cm, const std::string &name = "Burgers")
    {
      viscoelastic_detail::require(cm > 0, name + "/C_m", cm, "positive");
      ViscoelasticUnit u = kelvin(km, kk, ck, name);
      u.inv_cm           = 1.0 / cm;
      return u;
    }

    bool
    is_kelvin() const
    {
      return inv_cm == 0.0;
    }

    /// Relaxation time of the Kelvin mode, tau = C_k/(K_m+K_k) (REFERENCE.md 2.2).
    double
    tau() const
    {
      return ck / (km + kk);
    }

    /// Long-time stiffness of the generalized Kelvin chain, K_m K_k/(K_m+K_k) (0 for Burgers).
    double
    relaxed_stiffness() const
    {
      return is_kelvin() ? km * kk / (km + kk) : 0.0;
    }

    /// State of a chain loaded instantaneously to force f: only the series spring is strained.
    static State
    instantaneous(double f)
    {
      return {f, 0.0, 0.0};
    }

    /// Coefficients for step dt (>= 0).
    Step
    step(double dt, ViscoelasticIntegrator integrator) const
    {
      using namespace viscoelastic_detail;
      Step s;
      s.dt           = dt;
      s.integrator   = integrator;
      const double h = dt;
      s.hm           = 0.5 * h * inv_cm;
      if (integrator == ViscoelasticIntegrator::trapezoidal)
        {
          // REFERENCE.md 2.1: A = 1 + K_k dt/(2 C_k), B = 1 - K_k dt/(2 C_k),
          // X = dt/(2 C_k A) + dt/(2 C_m).
          const double a = 1.0 + kk * h / (2.0 * ck);
          s.b_over_a     = (1.0 - kk * h / (2.0 * ck)) / a;
          s.one_minus_ba = kk * h / (ck * a);
          s.hc           = h / (2.0 * ck * a);
          s.x            = s.hc + s.hm;
          s.inv_den      = 1.0 / (s.x + 1.0 / km);
          s.flex_minus_x = 1.0 / km - s.x;
          return s;
        }

      // Prescribed-force step of the Kelvin unit: C_k u_k' = f(t) - K_k u_k, f linear.
      const double za = -kk / ck * h;
      s.ek            = std::exp(za);
      s.c1            = h * phi1(za) / ck;
      s.c2            = h * phi2(za) / ck;

      if (is_kelvin())
        {
          // REFERENCE.md 2.3: lambda = (K_k+K_m)/C_k, E = exp(-lambda dt).
          const double z = -(kk + km) / ck * h;
          s.e            = std::exp(z);
          s.phi          = phi1(z);
          s.r            = km / (km + kk);
          return s;
        }

      // Burgers, exact exponential update (derived here). With x = (u_k, u_c):
      //   C_k u_k' = f - K_k u_k,  C_m u_c' = f,  f = K_m (u - u_k - u_c)
      //   =>  x' = -M (x - e2 u),  M = [[(K_m+K_k)/C_k, K_m/C_k], [K_m/C_m, K_m/C_m]]
      // (M e2 is the forcing vector). y = x - e2 u obeys y' = -M y - e2 v for u = u^n + v t, so
      //   y^{n+1} = exp(-M dt) y^n - dt phi1(-M dt) e2 v,   f = -K_m (y_1 + y_2).
      // M = D K with D = diag(1/C_k, 1/C_m) > 0 and K = [[K_m+K_k, K_m], [K_m, K_m]] SPD
      // (det K_m K_k), so M has two distinct real positive eigenvalues (M_12 M_21 > 0), and any
      // g(M) follows from Sylvester's formula g(M) = [g(l1)(M - l2) - g(l2)(M - l1)]/(l1 - l2).
      const double m11 = (km + kk) / ck, m12 = km / ck, m21 = km * inv_cm, m22 = km * inv_cm;
      const double tr = m11 + m22, det = m11 * m22 - m12 * m21;
      const double gap = std::sqrt((m11 - m22) * (m11 - m22) + 4.0 * m12 * m21); // l1 - l2
      const double l1  = 0.5 * (tr + gap);
      const double l2  = det / l1; // no cancellation for the small root
      const double e1 = std::exp(-l1 * h), e2 = std::exp(-l2 * h);
      s.p11           = (e1 * (m11 - l2) - e2 * (m11 - l1)) / gap;
      s.p12           = (e1 - e2) * m12 / gap;
      s.p21           = (e1 - e2) * m21 / gap;
      s.p22           = (e1 * (m22 - l2) - e2 * (m22 - l1)) / gap;
      const double q1 = phi1(-l1 * h), q2 = phi1(-l2 * h);
      s.w1 = (q1 - q2) * m12 / gap;                     // [phi1(-M dt) e2]_1
      s.w2 = (q1 * (m22 - l2) - q2 * (m22 - l1)) / gap; // [phi1(-M dt) e2]_2
      return s;
    }

    /**
     * Chain end displaced by du over the step (linearly in time), chain attached.
     */
    void
    advance_displacement(double du, const Step &c, State &s) const
    {
      const double f0 = s.f;
      if (c.integrator == ViscoelasticIntegrator::trapezoidal)
        {
          // Crank-Nicolson, REFERENCE.md 2.1:
          //   f^{n+1}   = [du + (1 - B/A) u_k^n - (X - 1/K_m) f^n] / (X + 1/K_m)
          //   u_k^{n+1} = [B u_k^n + dt/(2 C_k) (f^{n+1} + f^n)] / A
          //   u_c^{n+1} = u_c^n + dt/(2 C_m) (f^{n+1} + f^n)          (Burgers)
          const double f1 = (du + c.one_minus_ba * s.uk + c.flex_minus_x * f0) * c.inv_den;
          s.uk            = c.b_over_a * s.uk + c.hc * (f1 + f0);
          s.uc += c.hm * (f1 + f0);
          s.f = f1;
          return;
        }
      if (is_kelvin())
        {
          // Exact, REFERENCE.md 2.3, written incrementally: with u^n = u_k^n + f^n/K_m (the
          // chain end) and y = u_k - r u, r = K_m/(K_m+K_k) (y = -C_k u_k'/(K_m+K_k)):
          //   u_k^{n+1} = E u_k^n + (K_m/C_k)[u^n (1-E)/lambda + v (dt/lambda - (1-E)/lambda^2)]
          //   <=>  y^{n+1} = E y^n - r du (1-E)/(lambda dt),
          //   f^{n+1} = K_m (u^{n+1} - u_k^{n+1}) = f^n + K_m [(1-r) du - (y^{n+1} - y^n)].
          const double y0 = (kk * s.uk - f0) / (km + kk);
          const double y1 = c.e * y0 - c.r * du * c.phi;
          s.uk += (y1 - y0) + c.r * du;
          s.f = f0 + km * ((1.0 - c.r) * du - (y1 - y0));
          return;
        }
      // Exact Burgers update (see step()): y^n = (u_k, u_c - u) = (u_k, -(u_k + f/K_m)),
      // shifted so that u_c = 0 at the step start (the law depends on u - u_c only).
      const double y01 = s.uk, y02 = -(s.uk + f0 / km);
      const double y11 = c.p11 * y01 + c.p12 * y02 - c.w1 * du;
      const double y12 = c.p21 * y01 + c.p22 * y02 - c.w2 * du;
      s.f              = -km * (y11 + y12);
      s.uk             = y11;
      s.uc += (y12 - y02) + du;
    }

    /**
     * The chain carries a prescribed force, linear in time from s.f to f1 over the step: the
     * Kelvin unit and the Burgers dashpot evolve under it, the series spring takes f1/K_m.
     */
    void
    advance_force(double f1, const Step &c, State &s) const
    {
      const double f0 = s.f;
      if (c.integrator == ViscoelasticIntegrator::trapezoidal)
        // REFERENCE.md 2.1, the u_k line with the prescribed f^{n+1}
        s.uk = c.b_over_a * s.uk + c.hc * (f1 + f0);
      else
        // exact for linear f: u_k^{n+1} = e^{-a dt} u_k^n + (dt/C_k)[f^n phi1(-a dt)
        //                                 + (f^{n+1} - f^n) phi2(-a dt)],   a = K_k/C_k
        s.uk = c.ek * s.uk + c.c1 * f0 + c.c2 * (f1 - f0);
      s.uc += c.hm * (f1 + f0); // C_m u_c' = f, exact for linear f (both integrators)
      s.f = f1;
    }

    /// Elastic energy in the two springs, f^2/(2 K_m) + K_k u_k^2/2 (J).
    double
    stored_energy(const State &s) const
    {
      return 0.5 * s.f * s.f / km + 0.5 * kk * s.uk * s.uk;
    }
  };

  /**
   * @brief The seed paper's Eq. (21) with Eq. (13), used literally (K_k only where printed).
   *
   * For tests only: it is the general update only when K_k = K_m (REFERENCE.md 1, errata):
   *   f^{t+1} = (2 C_k K_m + K_m^2 dt)/(2 C_k + 2 K_m dt)
   *             [u^{t+1} - u^t + 2 K_k dt/(2 C_k + K_k dt) u_k^t
   *              + 2 C_k/(2 C_k K_m + K_m^2 dt) f^t]                                  (21)
   *   u_k^{t+1} = 2 C_k/(2 C_k + K_k dt)
   *               [(2 C_k - K_k dt)/(2 C_k) u_k^t + dt/(2 C_k)(f^{t+1} + f^t)]        (13)
   */
  inline void
  paper_eq21_step(const ViscoelasticUnit &u, double du, double dt, ViscoelasticUnit::State &s)
  {
    const double km = u.km, kk = u.kk, ck = u.ck;
    const double f1 =
      (2 * ck * km + km * km * dt) / (2 * ck + 2 * km * dt) *
      (du + 2 * kk * dt / (2 * ck + kk * dt) * s.uk + 2 * ck / (2 * ck * km + km * km * dt) * s.f);
    s.uk = 2 * ck / (2 * ck + kk * dt) *
           ((2 * ck - kk * dt) / (2 * ck) * s.uk + dt / (2 * ck) * (f1 + s.f));
    s.f = f1;
  }

  /// History of a Burgers contact. Default-constructed = a fresh contact.
  struct ViscoelasticContactState
  {
    ViscoelasticUnit::State normal;         ///< chain on the overlap
    ViscoelasticUnit::State shear;          ///< chain on the accumulated shear displacement
    bool                    loaded = false; ///< false until the first compute()
  };

  static_assert(std::is_trivially_copyable_v<ViscoelasticContactState>,
                "contact history must be a plain value (copied, migrated between ranks)");

  /**
   * @brief History of a generalized Kelvin contact: 5 doubles (40 bytes), no Burgers dashpot
   * and no flag. Default-constructed = a fresh contact, marked by normal.f = -1: a loaded
   * contact never carries tension (f_n >= 0 after every compute()), so a negative normal
   * force cannot be a loaded state. The force loop copies and stores one of these per contact
   * and per step: it is kept small on purpose (the Burgers state is 56 bytes).
   *
   * The normal chain's length u_k + f/K_m is tied to the overlap plus `offset`: 0 for a contact
   * as it forms; a contact put at rest at its force (settle_contact, dem/creep.h) moves its
   * Kelvin unit to f/K_k and adds that shift to the offset, so its force and its geometry stay
   * as they were.
   */
  struct KelvinContactState
  {
    /// One chain: force f it carries and displacement u_k of its Kelvin unit (as in
    /// ViscoelasticUnit::State, u_c = 0).
    struct Chain
    {
      double f  = 0.0; ///< N
      double uk = 0.0; ///< m
    };
    Chain  normal{-1.0, 0.0}; ///< chain on the overlap; f < 0 = fresh contact
    Chain  shear;             ///< chain on the accumulated shear displacement
    double offset = 0.0;      ///< m: the normal chain's length minus the overlap

    bool
    loaded() const
    {
      return !(normal.f < 0.0);
    }
  };

  static_assert(std::is_trivially_copyable_v<KelvinContactState>,
                "contact history must be a plain value (copied, migrated between ranks)");
  static_assert(sizeof(KelvinContactState) == 5 * sizeof(double), "no padding, no flag");

  namespace viscoelastic_detail
  {
    /**
     * @brief The step of one generalized Kelvin chain as an affine map, the same shape for
     * both integrators (so the contact kernel has no branch on the integrator):
     *
     *   attached (end displaced by du):  f^{n+1}   = ff f^n + fu u_k^n + fd du
     *                                    u_k^{n+1} = uf f^n + uu u_k^n + ud du
     *   prescribed force f^n -> f^{n+1}: u_k^{n+1} = pu u_k^n + p0 f^n + p1 f^{n+1}
     *
     * Trapezoidal (REFERENCE.md 2.1, C_m term dropped, X = dt/(2 C_k A)): the f line is
     * f^{n+1} = [du + (1 - B/A) u_k^n + (1/K_m - X) f^n]/(X + 1/K_m); substituted into
     * u_k^{n+1} = B/A u_k^n + X (f^{n+1} + f^n), the u_k line. Prescribed force: the same
     * u_k line, pu = B/A, p0 = p1 = X.
     * Exponential (REFERENCE.md 2.3, written incrementally as in
     * ViscoelasticUnit::advance_displacement), E = exp(-lambda dt), lambda = (K_k+K_m)/C_k,
     * r = K_m/(K_m+K_k), phi = (1-E)/(lambda dt):
     *   u_k^{n+1} = u_k^n - (1-E)(K_k u_k^n - f^n)/(K_m+K_k) + r (1 - phi) du
     *   f^{n+1}   = f^n + K_m (1-E)(K_k u_k^n - f^n)/(K_m+K_k) + K_m (1 - r + r phi) du;
     * prescribed force (exact for f linear over the step, a = K_k/C_k):
     *   u_k^{n+1} = e^{-a dt} u_k^n + (dt/C_k)[phi1 f^n + phi2 (f^{n+1} - f^n)].
     * 1 - E comes from expm1, so the coefficients keep full precision at small dt.
     */
    struct KelvinStep
    {
      double inv_km = 0.0;                 ///< 1/K_m (the chain end)
      double ff = 0.0, fu = 0.0, fd = 0.0; ///< attached, force line
      double uf = 0.0, uu = 0.0, ud = 0.0; ///< attached, u_k line
      double pu = 0.0, p0 = 0.0, p1 = 0.0; ///< prescribed force

      static KelvinStep
      of(const ViscoelasticUnit &u, double dt, ViscoelasticIntegrator integ)
      {
        KelvinStep k;
        k.inv_km = 1.0 / u.km;
        if (integ == ViscoelasticIntegrator::trapezoidal)
          {
            const ViscoelasticUnit::Step c = u.step(dt, integ);
            k.ff                           = c.flex_minus_x * c.inv_den;
            k.fu                           = c.one_minus_ba * c.inv_den;
            k.fd                           = c.inv_den;
            k.uf                           = c.hc * (1.0 + k.ff);
            k.uu                           = c.b_over_a + c.hc * k.fu;
            k.ud                           = c.hc * k.fd;
            k.pu                           = c.b_over_a;
            k.p0                           = c.hc;
            k.p1                           = c.hc;
            return k;
          }
        const double z   = -(u.kk + u.km) / u.ck * dt;
        const double ome = -std::expm1(z); // 1 - E
        const double phi = phi1(z);
        const double r   = u.km / (u.km + u.kk);
        k.ff             = 1.0 - r * ome;
        k.fu             = r * u.kk * ome;
        k.fd             = u.km * (1.0 - r + r * phi);
        k.uf             = ome / (u.km + u.kk);
        k.uu             = 1.0 - ome * u.kk / (u.km + u.kk);
        k.ud             = r * (1.0 - phi);
        const double za  = -u.kk / u.ck * dt;
        const double c1 = dt * phi1(za) / u.ck, c2 = dt * phi2(za) / u.ck;
        k.pu = std::exp(za);
        k.p0 = c1 - c2;
        k.p1 = c2;
        return k;
      }
    };

    /**
     * @brief The generalized Kelvin contact kernel (the hot path of KelvinLaw): the rules of
     * viscoelastic_force below for C_m = infinity, with the steps as KelvinStep maps.
     */
    inline ContactForce
    kelvin_force(const ViscoelasticUnit  &normal,
                 const KelvinStep        &cn,
                 const ViscoelasticUnit  &shear,
                 const KelvinStep        &cs,
                 double                   mu,
                 const ContactKinematics &k,
                 KelvinContactState      &st)
    {
      if (!st.loaded())
        {
          // instantaneous elastic state (REFERENCE.md 2.2 at t = 0), Kelvin units unstrained
          const double fn  = normal.km * k.overlap;
          const double fs  = shear.km * k.shear_increment;
          const double cap = mu * fn;
          st.normal        = {fn, 0.0};
          st.shear         = {std::abs(fs) > cap ? std::copysign(cap, fs) : fs, 0.0};
          return {st.normal.f, -st.shear.f};
        }

      // normal: the chain end moves from u_k + f/K_m to the overlap + offset; no tension
      const double f0 = st.normal.f, v0 = st.normal.uk;
      const double du = (k.overlap + st.offset) - (v0 + f0 * cn.inv_km);
      double       fn = cn.ff * f0 + cn.fu * v0 + cn.fd * du;
      double       uk = cn.uf * f0 + cn.uu * v0 + cn.ud * du;
      if (fn < 0.0)
        {
          // the chain comes off: prescribed-force step from f^n to 0
          fn = 0.0;
          uk = cn.pu * v0 + cn.p0 * f0;
        }
      st.normal = {fn, uk};

      // shear: trial attached step, then the Coulomb cap as a prescribed-force step
      const double g0 = st.shear.f, w0 = st.shear.uk, ds = k.shear_increment;
      double       fs  = cs.ff * g0 + cs.fu * w0 + cs.fd * ds;
      double       uks = cs.uf * g0 + cs.uu * w0 + cs.ud * ds;
      const double cap = mu * fn;
      if (std::abs(fs) > cap)
        {
          fs  = std::copysign(cap, fs);
          uks = cs.pu * w0 + cs.p0 * g0 + cs.p1 * fs;
        }
      st.shear = {fs, uks};
      return {fn, -fs};
    }

    /**
     * The contact kernel of BurgersLaw (and the reference form of kelvin_force).
     *
     * Fresh contact (state default): instantaneous elastic state, f_n = K_m u0, f_s = -K_m du_s,
     * Kelvin units unstrained (the analytic solution at t = 0, REFERENCE.md 2.2).
     *
     * Normal, no tension: the chain pushes only. The trial step assumes the chain attached
     * (its end at the overlap u^{n+1}); if that gives f < 0 the chain has come off the surface:
     * f = 0 and the step is redone as a prescribed-force step from f^n to 0, so the Kelvin unit
     * recovers freely (C_k u_k' = -K_k u_k, u_k -> 0), the Burgers dashpot keeps its
     * displacement, and the chain length u_k + u_c exceeds the overlap (a gap, no force). The
     * chain pushes again once the overlap exceeds u_k + u_c: every step works on the total
     * overlap through du = u^{n+1} - (u_k + u_c + f/K_m).
     *
     * Shear, Coulomb cap |f_s| <= mu f_n: if the trial step exceeds the cap, the step is redone
     * as a prescribed-force step with the force going linearly from f^n to +-mu f_n: the shear
     * Kelvin unit (and Burgers dashpot) keeps evolving under the capped force, the series spring
     * carries exactly the capped force, and the rest of the shear increment is slip. The slip is
     * never stored: the chain is tracked incrementally from its end u_k + u_c + f/K_m, so
     * f = K_m (u - u_slip - u_k - u_c) holds after the cap by redefining the slip part of u.
     * On reversal the chain unloads from the capped state along its own (instantaneously K_m)
     * branch.
     */
    inline ContactForce
    viscoelastic_force(const ViscoelasticUnit       &normal,
                       const ViscoelasticUnit::Step &cn,
                       const ViscoelasticUnit       &shear,
                       const ViscoelasticUnit::Step &cs,
                       double                        mu,
                       const ContactKinematics      &k,
                       ViscoelasticContactState     &st)
    {
      if (!st.loaded)
        {
          st.loaded        = true;
          st.normal        = ViscoelasticUnit::instantaneous(normal.km * k.overlap);
          const double fs  = shear.km * k.shear_increment;
          const double cap = mu * st.normal.f;
          st.shear =
            ViscoelasticUnit::instantaneous(std::abs(fs) > cap ? std::copysign(cap, fs) : fs);
          return {st.normal.f, -st.shear.f};
        }

      // normal: chain end moves from u_k + u_c + f/K_m to the overlap
      const ViscoelasticUnit::State n0 = st.normal;
      normal.advance_displacement(k.overlap - (n0.uk + n0.uc + n0.f / normal.km), cn, st.normal);
      if (st.normal.f < 0.0)
        {
          st.normal = n0;
          normal.advance_force(0.0, cn, st.normal);
        }

      // shear: the chain's displacement is the accumulated shear increment (f_s on b = -f)
      const ViscoelasticUnit::State s0 = st.shear;
      shear.advance_displacement(k.shear_increment, cs, st.shear);
      const double cap = mu * st.normal.f;
      if (std::abs(st.shear.f) > cap)
        {
          const double f1 = std::copysign(cap, st.shear.f);
          st.shear        = s0;
          shear.advance_force(f1, cs, st.shear);
        }
      return {st.normal.f, -st.shear.f};
    }

    /// Common members of KelvinLaw and BurgersLaw: the constants of the two chains.
    struct ViscoelasticLawBase
    {
      ViscoelasticUnit       normal;
      ViscoelasticUnit       shear;
      double                 mu         = 0.0;
      ViscoelasticIntegrator integrator = ViscoelasticIntegrator::exponential;

      /// Stiffness bound for the critical time step: the instantaneous stiffness K_m
      /// (REFERENCE.md 2.4).
      double
      normal_stiffness() const
      {
        return normal.km;
      }
      double
      shear_stiffness() const
      {
        return shear.km;
      }

    protected:
      void
      check_mu(const std::string &name) const
      {
        require(mu >= 0, name + "/friction", mu, "non-negative");
      }
    };
  } // namespace viscoelastic_detail

  /// Constants of one direction of a generalized Kelvin contact.
  struct KelvinParameters
  {
    double km; ///< series spring K_m (N/m)
    double kk; ///< Kelvin spring K_k (N/m)
    double ck; ///< Kelvin dashpot C_k (N s/m)
  };

  /// Constants of one direction of a Burgers contact.
  struct BurgersParameters
  {
    double km; ///< series spring K_m (N/m)
    double kk; ///< Kelvin spring K_k (N/m)
    double ck; ///< Kelvin dashpot C_k (N s/m)
    double cm; ///< series dashpot C_m (N s/m)
  };

  /**
   * @brief Generalized Kelvin contact (seed paper, REFERENCE.md 2): K_m in series with
   * K_k || C_k, in the normal and the shear direction, no tension, Coulomb slip.
   * See viscoelastic_detail::viscoelastic_force for the slip and no-tension rules.
   */
  struct KelvinLaw : viscoelastic_detail::ViscoelasticLawBase
  {
    static constexpr const char *name = "kelvin";

    KelvinLaw() = default;
    /// dt > 0 precomputes the step coefficients for that step (see set_time_step).
    KelvinLaw(const KelvinParameters &n,
              const KelvinParameters &s,
              double                  friction,
              ViscoelasticIntegrator  integ,
              double                  dt = -1.0)
    {
      normal     = ViscoelasticUnit::kelvin(n.km, n.kk, n.ck, "Kelvin normal");
      shear      = ViscoelasticUnit::kelvin(s.km, s.kk, s.ck, "Kelvin shear");
      mu         = friction;
      integrator = integ;
      check_mu("Kelvin");
      if (dt >= 0)
        set_time_step(dt);
    }

    using State = KelvinContactState;

    /// Precomputes the step maps for dt (the loop's step, set once per list build); other dt
    /// are computed on the fly in compute() (a few exp per call).
    void
    set_time_step(double dt)
    {
      step_dt_     = dt;
      step_integ_  = integrator;
      normal_step_ = viscoelastic_detail::KelvinStep::of(normal, dt, integrator);
      shear_step_  = viscoelastic_detail::KelvinStep::of(shear, dt, integrator);
    }

    /// The hot path is small enough to be inlined into the force loop; a step other than the
    /// precomputed one goes through an out-of-line call (it needs a few exp).
    ContactForce
    compute(const ContactKinematics &k, State &s) const
    {
      if (k.dt == step_dt_ && step_integ_ == integrator)
        return viscoelastic_detail::kelvin_force(
          normal, normal_step_, shear, shear_step_, mu, k, s);
      return compute_other_step(k, s);
    }

    /// Energy dissipated by Coulomb slip in the step (J, energy tracking only): |f_s| times
    /// the part of the shear increment the chain did not take, du_s - (change of its end
    /// u_k + f/K_m), when the cap was hit (a fresh chain starts at 0). The dashpots' own
    /// dissipation is not counted here.
    double
    slip_work(const ContactKinematics &k, const State &before, const State &after) const
    {
      const double fs = std::abs(after.shear.f);
      if (!(fs >= mu * after.normal.f) || fs == 0.0)
        return 0.0;
      const double e0 = before.shear.uk + before.shear.f / shear.km;
      const double e1 = after.shear.uk + after.shear.f / shear.km;
      return fs * std::abs(k.shear_increment - (e1 - e0));
    }

    /// Elastic energy in the springs of both chains (J); dashpots store none.
    double
    stored_energy(const ContactKinematics &, const State &s) const
    {
      if (!s.loaded())
        return 0.0;
      const ViscoelasticUnit::State n{s.normal.f, s.normal.uk, 0.0}, t{s.shear.f, s.shear.uk, 0.0};
      return normal.stored_energy(n) + shear.stored_energy(t);
    }

  private:
    [[gnu::noinline]] ContactForce
    compute_other_step(const ContactKinematics &k, State &s) const
    {
      using viscoelastic_detail::KelvinStep;
      return viscoelastic_detail::kelvin_force(normal,
                                               KelvinStep::of(normal, k.dt, integrator),
                                               shear,
                                               KelvinStep::of(shear, k.dt, integrator),
                                               mu,
                                               k,
                                               s);
    }

    double                          step_dt_    = -1.0; ///< dt of the precomputed maps
    ViscoelasticIntegrator          step_integ_ = ViscoelasticIntegrator::exponential;
    viscoelastic_detail::KelvinStep normal_step_, shear_step_;
  };

  /**
   * @brief Burgers contact: the generalized Kelvin chain plus a dashpot C_m in series
   * (REFERENCE.md 2), normal and shear, no tension, Coulomb slip.
   */
  struct BurgersLaw : viscoelastic_detail::ViscoelasticLawBase
  {
    static constexpr const char *name = "burgers";

    BurgersLaw() = default;
    BurgersLaw(const BurgersParameters &n,
               const BurgersParameters &s,
               double                   friction,
               ViscoelasticIntegrator   integ,
               double                   dt = -1.0)
    {
      normal     = ViscoelasticUnit::burgers(n.km, n.kk, n.ck, n.cm, "Burgers normal");
      shear      = ViscoelasticUnit::burgers(s.km, s.kk, s.ck, s.cm, "Burgers shear");
      mu         = friction;
      integrator = integ;
      check_mu("Burgers");
      if (dt >= 0)
        set_time_step(dt);
    }

    using State = ViscoelasticContactState;

    /// Precomputes the step coefficients for dt (the loop's step); other dt are computed
    /// on the fly in compute() (a few exp per call).
    void
    set_time_step(double dt)
    {
      normal_step_ = normal.step(dt, integrator);
      shear_step_  = shear.step(dt, integrator);
    }

    ContactForce
    compute(const ContactKinematics &k, State &s) const
    {
      using viscoelastic_detail::viscoelastic_force;
      if (k.dt == normal_step_.dt && normal_step_.integrator == integrator)
        return viscoelastic_force(normal, normal_step_, shear, shear_step_, mu, k, s);
      return viscoelastic_force(
        normal, normal.step(k.dt, integrator), shear, shear.step(k.dt, integrator), mu, k, s);
    }

    /// Slip dissipation as KelvinLaw::slip_work, the chain end u_k + u_c + f/K_m.
    double
    slip_work(const ContactKinematics &k, const State &before, const State &after) const
    {
      const double fs = std::abs(after.shear.f);
      if (!(fs >= mu * after.normal.f) || fs == 0.0)
        return 0.0;
      const double e0 = before.shear.uk + before.shear.uc + before.shear.f / shear.km;
      const double e1 = after.shear.uk + after.shear.uc + after.shear.f / shear.km;
      return fs * std::abs(k.shear_increment - (e1 - e0));
    }

    /// Elastic energy in the springs of both chains (J); dashpots store none.
    double
    stored_energy(const ContactKinematics &, const State &s) const
    {
      return normal.stored_energy(s.normal) + shear.stored_energy(s.shear);
    }

  private:
    ViscoelasticUnit::Step normal_step_, shear_step_;
  };
} // namespace cairn::dem
