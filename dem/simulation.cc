#include "simulation.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>
#include <unordered_map>

#include "error.h"
#include "random.h"

namespace cairn::dem
{
  namespace
  {
    std::string
    fmt(double v)
    {
      std::ostringstream s;
      s.precision(6);
      s << v;
      return s.str();
    }

    template <typename T>
    void
    append_bytes(std::vector<char> &buf, const T &value)
    {
      const std::size_t n = buf.size();
      buf.resize(n + sizeof(T));
      std::memcpy(buf.data() + n, &value, sizeof(T));
    }

    double
    sign(double v)
    {
      return (v > 0) - (v < 0);
    }

    /// Calls f(law, bonds) with the installed bonds when their model corrodes and its
    /// corrosion is on (ParallelBondLaw or FlatJointLaw with beta_1 > 0); nothing otherwise.
    template <typename Stores, typename F>
    void
    with_corroding_bonds(Stores &stores, F &&f)
    {
      std::visit(
        [&](auto &bs) {
          using Model = std::decay_t<decltype(bs.law)>;
          if constexpr (can_corrode<Model>)
            if (bs.law.corrodes())
              f(bs.law, bs.bonds);
        },
        stores);
    }

    /// Calls f(law, bonds) with the installed bonds when their model creeps and its
    /// viscosity is on (FlatJointLaw with viscous elements); nothing otherwise.
    template <typename Stores, typename F>
    void
    with_viscous_bonds(Stores &stores, F &&f)
    {
      std::visit(
        [&](auto &bs) {
          using Model = std::decay_t<decltype(bs.law)>;
          if constexpr (can_creep<Model>)
            if (bs.law.viscous())
              f(bs.law, bs.bonds);
        },
        stores);
    }

    /**
     * The largest relative drop of a viscous flat-joint element's force |(F_e, F_s,e)| in a
     * creep step: the contacts' measure (dem/creep.h, force_drop, the same Creep/drop
     * measure; the normal force of an unbonded element clamped at 0, a bonded one's not),
     * relative to the larger of that force and the force of its Kelvin units, |(K_k u_k)| of
     * its two chains. An element whose force the excavation took away keeps the Kelvin
     * units of its in-situ force: it recovers, its force moves back, and relative to its own
     * small force that move is huge (a bonded element in slight tension that recovers
     * towards compression loses |F_e| on the way) while its clamp is not at stake; relative
     * to its units' force it is the creep of a loaded chain, (K_m/K_k)(1 - exp(-K_k Dt/C_k)).
     * For an element creeping under its load (K_k u_k below its force) the measure is
     * contact_drop's. A contact needs no such scale: its normal force is clamped at 0, so its
     * recovery is a gain, which the `loss` measure does not count, while a bonded element's
     * normal force passes through 0 in tension and compression alike.
     */
    template <typename Law>
    double
    viscous_element_drop(const Law                     &law,
                         const typename Law::CreepStep &c,
                         const typename Law::Section   &s,
                         const typename Law::State     &st,
                         bool                           losses_only)
    {
      double most = 0;
      for (int e = 0; e < law.elements; ++e)
        {
          const typename Law::Element &el = st.element[e];
          const double fn = law.element_force(s, st, e), f = std::hypot(fn, el.fs);
          const double units =
            std::hypot(law.viscosity.normal.kk_over_km * s.kn * s.length * el.ukn,
                       law.viscosity.shear.kk_over_km * Law::shear_spring(s, el) * el.uks);
          const double scale = std::max(f, units);
          if (!(scale > 0))
            continue;
          const typename Law::ElementCreep r = law.element_creep(c, s, el, fn);
          const ForceLoss                  l{fn, el.fs, r.loss_n, r.loss_s, !el.bonded};
          most = std::max(most, force_drop(l, scale, losses_only));
        }
      return most;
    }
  } // namespace

  Simulation::Simulation(MPI_Comm                    comm,
                         const Domain               &domain,
                         const SimulationParameters &prm,
                         const ContactModel         &ball_law,
                         const ContactModel         &wall_law)
    : comm_(comm)
    , domain_(domain)
    , prm_(prm)
  {
    if (ball_law.index() != wall_law.index())
      throw InputError("Wall contact/model: must be the same law as the ball contacts (" +
                       model_name(ball_law) + "), got " + model_name(wall_law));
    require_non_negative("Damping/local damping", prm_.local_damping);
    if (prm_.local_damping >= 1)
      throw InputError("Damping/local damping: must be below 1, got " + fmt(prm_.local_damping));
    require_non_negative("Damping/viscous normal ratio", prm_.viscous_normal);
    require_non_negative("Damping/viscous shear ratio", prm_.viscous_shear);
    require_non_negative("Time stepping/time step", prm_.time_step);
    require_positive("Time stepping/safety factor", prm_.safety_factor);
    if (prm_.safety_factor > 1)
      throw InputError("Time stepping/safety factor: must not exceed 1, got " +
                       fmt(prm_.safety_factor));
    require_non_negative("Contact detection/skin", prm_.skin);
    std::visit(
      [&](const auto &law) {
        using Law = std::decay_t<decltype(law)>;
        ContactStore<Law> store;
        store.ball_law = law;
        store.wall_law = std::get<Law>(wall_law);
        stores_        = std::move(store);
      },
      ball_law);
    for (int d = 0; d < 2; ++d)
      if (!(domain_.hi[d] > domain_.lo[d]))
        throw InputError("Domain: the box must have hi > lo on both axes");
  }

  Balls::Record
  Simulation::make_ball(BallId id, const Vec2 &x, double radius, double density)
  {
    Balls::Record r;
    r.id      = id;
    r.x       = x;
    r.radius  = radius;
    r.mass    = density * M_PI * radius * radius;
    r.inertia = 0.5 * r.mass * radius * radius;
    return r;
  }

  void
  Simulation::add_ball(const Balls::Record &ball)
  {
    pending_.push_back(ball);
  }

  std::size_t
  Simulation::add_wall(const Wall &wall)
  {
    if (!(wall.length() > 0))
      throw InputError("Walls: wall " + std::to_string(walls_.size()) + " has zero length");
    walls_.push_back(wall);
    return walls_.size() - 1;
  }

  long
  Simulation::total_balls() const
  {
    long n = balls_.n_owned, total = 0;
    MPI_Allreduce(&n, &total, 1, MPI_LONG, MPI_SUM, comm_);
    return total;
  }

  void
  Simulation::setup()
  {
    if (pending_.empty())
      throw InputError("Balls: the scene has no balls");
    double r_sum = 0;
    for (const auto &b : pending_)
      {
        const std::string id = "Balls: ball " + std::to_string(b.id);
        if (!(b.radius > 0))
          throw InputError(id + " has radius " + fmt(b.radius) + ", must be positive");
        if (!(b.mass > 0) || !(b.inertia > 0))
          throw InputError(id + " has mass " + fmt(b.mass) + ", must be positive");
        for (int d = 0; d < 2; ++d)
          if (!domain_.periodic[d] &&
              !(b.x[d] - b.radius >= domain_.lo[d] && b.x[d] + b.radius <= domain_.hi[d]))
            throw InputError(id + " at (" + fmt(b.x.x()) + ", " + fmt(b.x.y()) +
                             ") is outside the domain [" + fmt(domain_.lo.x()) + ", " +
                             fmt(domain_.hi.x()) + "] x [" + fmt(domain_.lo.y()) + ", " +
                             fmt(domain_.hi.y()) + "]");
        max_radius_ = std::max(max_radius_, b.radius);
        r_sum += b.radius;
      }
    {
      std::vector<BallId> ids;
      ids.reserve(pending_.size());
      for (const auto &b : pending_)
        ids.push_back(b.id);
      std::sort(ids.begin(), ids.end());
      if (std::adjacent_find(ids.begin(), ids.end()) != ids.end())
        throw InputError("Balls: two balls have the same id " +
                         std::to_string(*std::adjacent_find(ids.begin(), ids.end())));
    }
    skin_       = prm_.skin > 0 ? prm_.skin : 0.2 * r_sum / pending_.size();
    max_radius_ = std::max(max_radius_, prm_.max_radius);
    reach_      = 2 * max_radius_ + skin_;
    decomp_     = std::make_unique<Decomposition>(comm_, domain_, reach_);
    {
      std::vector<double> xs;
      xs.reserve(pending_.size());
      for (auto &b : pending_)
        {
          for (int d = 0; d < 2; ++d)
            if (domain_.periodic[d])
              {
                const double L = domain_.length(d);
                b.x[d] -= L * std::floor((b.x[d] - domain_.lo[d]) / L);
                if (b.x[d] >= domain_.hi[d])
                  b.x[d] = domain_.lo[d];
              }
          xs.push_back(b.x.x());
        }
      decomp_->set_cuts(xs);
    }
    for (const auto &b : pending_)
      if (decomp_->owns(b.x))
        balls_.push_back(b);
    balls_.n_owned = balls_.size();
    pending_.clear();
    pending_.shrink_to_fit();

    wall_sums_.reset(walls_.size());

    setup_done_   = true;
    need_rebuild_ = true;
    detect_contacts();
    if (prm_.time_step > 0 && prm_.time_step > dt_crit_ && !prm_.allow_above_critical)
      throw InputError("Time stepping/time step: " + fmt(prm_.time_step) +
                       " s is above the critical step " + fmt(dt_crit_) +
                       " s of this scene (min sqrt(m/k) over the balls)");
    diag_.step = 0;
  }

  bool
  Simulation::rebuild_due()
  {
    if (!need_rebuild_)
      {
        double local = 0;
        for (std::size_t i = 0; i < balls_.n_owned; ++i)
          local = std::max(local, (balls_.x[i] - x_at_build_[i]).squaredNorm());
        if (contact_released_)
          local = HUGE_VAL; // a broken contact bond: its pair joins the contact list
        double global = local;
        if (decomp_->n_ranks() > 1)
          MPI_Allreduce(&local, &global, 1, MPI_DOUBLE, MPI_MAX, comm_);
        need_rebuild_ = global > 0.25 * skin_ * skin_;
      }
    return need_rebuild_;
  }

  void
  Simulation::detect_contacts()
  {
    if (!rebuild_due())
      return;
    std::visit([this](auto &store, auto &bonds) { rebuild(store, bonds); }, stores_, bond_stores_);
    need_rebuild_     = false;
    contact_released_ = false;
  }

  template <typename Law, typename Model>
  void
  Simulation::rebuild(ContactStore<Law> &store, BondStore<Model> &bs)
  {
    using KeyedState = typename ContactStore<Law>::KeyedState;
    // 1. Keep the history of every current contact, named by its global ids.
    std::vector<KeyedState> old;
    old.reserve(store.pairs.size() + store.wall_pairs.size());
    for (std::size_t k = 0; k < store.pairs.size(); ++k)
      old.push_back({store.keys[k], store.pairs[k].s});
    const std::size_t n_ball_states = old.size();
    for (const auto &w : store.wall_pairs)
      old.push_back({PairKey{-1 - static_cast<BallId>(w.wall), balls_.id[w.i]}, w.s});
    // Histories kept across a removal of balls (remove_owned with keep_history) are not
    // attached to slots: they stay on this rank (the removal rebuilds without migration).
    old.insert(old.end(), store.pending.begin(), store.pending.end());
    store.pending.clear();

    // 2. Balls that leave this rank take the history of their contacts and bonds along.
    std::vector<std::int8_t> dir(balls_.n_owned, -1);
    bool                     any_leaving = false;
    for (std::size_t i = 0; i < balls_.n_owned; ++i)
      {
        dir[i]      = static_cast<std::int8_t>(decomp_->migration_direction(balls_.x[i]));
        any_leaving = any_leaving || dir[i] >= 0;
      }
    using KeyedBond = typename BondStore<Model>::Keyed;
    std::vector<KeyedBond> keyed_bonds;
    keyed_bonds.reserve(bs.bonds.size() + bs.pending.size());
    for (std::size_t k = 0; k < bs.bonds.size(); ++k)
      keyed_bonds.emplace_back(bs.keys[k], bs.bonds[k].s);
    keyed_bonds.insert(keyed_bonds.end(), bs.pending.begin(), bs.pending.end());
    bs.pending.clear();
    std::vector<char> payload[2];
    if (any_leaving)
      {
        auto direction_of = [&](std::uint32_t i) { return i < balls_.n_owned ? dir[i] : -1; };
        std::vector<KeyedState> states[2];
        std::vector<KeyedBond>  bonds[2];
        for (std::size_t k = 0; k < store.pairs.size(); ++k)
          {
            const int di = direction_of(store.pairs[k].i), dj = direction_of(store.pairs[k].j);
            if (di >= 0)
              states[di].push_back(old[k]);
            if (dj >= 0 && dj != di)
              states[dj].push_back(old[k]);
          }
        for (std::size_t k = 0; k < store.wall_pairs.size(); ++k)
          if (const int di = direction_of(store.wall_pairs[k].i); di >= 0)
            states[di].push_back(old[n_ball_states + k]);
        for (std::size_t k = 0; k < bs.bonds.size(); ++k)
          {
            const int di = direction_of(bs.bonds[k].i), dj = direction_of(bs.bonds[k].j);
            if (di >= 0)
              bonds[di].push_back(keyed_bonds[k]);
            if (dj >= 0 && dj != di)
              bonds[dj].push_back(keyed_bonds[k]);
          }
        // Block: [count][states...][count][bonds...]
        for (int d = 0; d < 2; ++d)
          {
            append_bytes(payload[d], static_cast<std::uint64_t>(states[d].size()));
            for (const auto &ks : states[d])
              append_bytes(payload[d], ks);
            append_bytes(payload[d], static_cast<std::uint64_t>(bonds[d].size()));
            for (const auto &kb : bonds[d])
              append_bytes(payload[d], kb);
          }
      }

    // 3. Migration and periodic wrap.
    balls_.clear_ghosts();
    decomp_->wrap(balls_);
    std::vector<char> received;
    decomp_->migrate(balls_, dir, payload, received);
    for (std::size_t pos = 0; pos + 2 * sizeof(std::uint64_t) <= received.size();)
      {
        std::uint64_t n;
        std::memcpy(&n, received.data() + pos, sizeof n);
        pos += sizeof n;
        for (std::uint64_t k = 0; k < n; ++k, pos += sizeof(KeyedState))
          {
            KeyedState ks;
            std::memcpy(&ks, received.data() + pos, sizeof ks);
            old.push_back(ks);
          }
        std::memcpy(&n, received.data() + pos, sizeof n);
        pos += sizeof n;
        for (std::uint64_t k = 0; k < n; ++k, pos += sizeof(KeyedBond))
          {
            KeyedBond kb;
            std::memcpy(static_cast<void *>(&kb), received.data() + pos, sizeof kb);
            keyed_bonds.push_back(kb);
          }
      }
    std::sort(old.begin(), old.end(), [](const KeyedState &l, const KeyedState &r) {
      return l.key < r.key;
    });

    // 4. Ghosts and the new candidate pairs (sorted by key), merged with the old history.
    decomp_->build_ghosts(balls_);
    std::vector<CandidatePair> cand;
    find_pairs(balls_, skin_, reach_, cand);
    store.pairs.clear();
    store.keys.clear();
    store.pairs.reserve(cand.size());
    store.keys.reserve(cand.size());
    auto it = old.begin();
    while (it != old.end() && it->key.a < 0)
      ++it; // wall states sort first
    // Pairs held by a bond (a model with holds_pair, e.g. an intact contact bond) stay out
    // of the contact list (the bond loop carries them; a freed one is back at the rebuild that
    // its release asks for). The bonds sorted by key here are merged against the sorted
    // candidates (relink_bonds needs them sorted too).
    if constexpr (Model::holds_pair)
      std::sort(keyed_bonds.begin(), keyed_bonds.end(), [](const KeyedBond &l, const KeyedBond &r) {
        return l.first < r.first;
      });
    auto bt = keyed_bonds.cbegin();
    for (const auto &c : cand)
      {
        if constexpr (Model::holds_pair)
          {
            while (bt != keyed_bonds.cend() && bt->first < c.key)
              ++bt;
            if (bt != keyed_bonds.cend() && bt->first == c.key)
              continue;
          }
        while (it != old.end() && it->key < c.key)
          ++it;
        typename Law::State s{};
        if (it != old.end() && it->key == c.key)
          s = it->s;
        store.pairs.push_back({c.i, c.j, s});
        store.keys.push_back(c.key);
      }

    // 5. Ball-wall candidates, walls outer so each ball meets its walls in wall order.
    std::map<std::pair<BallId, BallId>, typename Law::State> wall_states;
    for (const auto &ks : old)
      if (ks.key.a < 0)
        wall_states[{ks.key.a, ks.key.b}] = ks.s;
    store.wall_pairs.clear();
    for (std::uint32_t w = 0; w < walls_.size(); ++w)
      for (std::uint32_t i = 0; i < balls_.n_owned; ++i)
        {
          Vec2 n;
          if (walls_[w].distance(balls_.x[i], n) < balls_.radius[i] + skin_)
            {
              typename Law::State s{};
              if (auto f = wall_states.find({-1 - static_cast<BallId>(w), balls_.id[i]});
                  f != wall_states.end())
                s = f->second;
              store.wall_pairs.push_back({w, i, s});
            }
        }

    relink_bonds(bs, keyed_bonds);

    x_at_build_.assign(balls_.x.begin(), balls_.x.begin() + balls_.n_owned);
    ++rebuilds_;
    estimate_time_step(store, bs);
  }

  template <typename Law, typename Model>
  void
  Simulation::estimate_time_step(ContactStore<Law> &store, const BondStore<Model> &bs)
  {
    // PFC's estimate (REFERENCE.md 3): per ball sqrt(m / sum k) and sqrt(I / sum k_rot), summed
    // over the ball's potential contacts (pairs within the skin), at least one contact.
    const std::size_t   n = balls_.n_owned;
    std::vector<double> kt(n, 0.0), kr(n, 0.0);
    const double        kb  = store.ball_law.normal_stiffness() + store.ball_law.shear_stiffness();
    const double        ksb = store.ball_law.shear_stiffness();
    for (const auto &p : store.pairs)
      {
        kt[p.i] += kb;
        kr[p.i] += ksb * balls_.radius[p.i] * balls_.radius[p.i];
        if (p.j < n)
          {
            kt[p.j] += kb;
            kr[p.j] += ksb * balls_.radius[p.j] * balls_.radius[p.j];
          }
      }
    const double kw = store.wall_law.normal_stiffness() + store.wall_law.shear_stiffness();
    for (const auto &p : store.wall_pairs)
      {
        kt[p.i] += kw;
        kr[p.i] += store.wall_law.shear_stiffness() * balls_.radius[p.i] * balls_.radius[p.i];
      }
    // Bonds add their model's stiffnesses (a parallel bond k_n A + k_s A and
    // k_n I + k_s A R^2; a contact bond the contact springs it holds).
    for (const auto &b : bs.bonds)
      {
        const auto   sec = bond_section(bs.law, balls_.radius[b.i], balls_.radius[b.j], b.s);
        const double k_t = bs.law.translational_stiffness(sec);
        for (const std::uint32_t e : {b.i, b.j})
          if (e < n)
            {
              kt[e] += k_t;
              kr[e] += bs.law.rotational_stiffness(sec, balls_.radius[e]);
            }
      }
    for (std::size_t i = 0; i < n; ++i)
      kt[i] += balls_.tether_k[i];
    double dt = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < n; ++i)
      {
        if ((balls_.fixity[i] & dof_all) == dof_all)
          continue;
        if (kt[i] == 0)
          {
            kt[i] = kb;
            kr[i] = ksb * balls_.radius[i] * balls_.radius[i];
          }
        if (kt[i] > 0)
          dt = std::min(dt, std::sqrt(balls_.mass[i] / kt[i]));
        if (kr[i] > 0)
          dt = std::min(dt, std::sqrt(balls_.inertia[i] / kr[i]));
      }
    MPI_Allreduce(&dt, &dt_crit_, 1, MPI_DOUBLE, MPI_MIN, comm_);
    if (!std::isfinite(dt_crit_))
      dt_crit_ = 1.0; // every ball is fixed
    if (prm_.time_step > 0)
      {
        if (prm_.time_step > dt_crit_ && step_ > 0 && !prm_.allow_above_critical)
          throw std::runtime_error(
            "step " + std::to_string(step_) + ": the time step " + fmt(prm_.time_step) +
            " s is now above the critical step " + fmt(dt_crit_) +
            " s (the packing became denser or stiffer); lower Time stepping/time step");
        dt_ = prm_.time_step;
      }
    else
      dt_ = prm_.safety_factor * dt_crit_;
    if constexpr (has_time_step<Law>::value)
      {
        store.ball_law.set_time_step(dt_);
        store.wall_law.set_time_step(dt_);
      }
  }

  void
  Simulation::compute_forces(const bool diagnose)
  {
    std::fill(balls_.f.begin(), balls_.f.end(), Vec2::Zero());
    std::fill(balls_.moment.begin(), balls_.moment.end(), 0.0);
    wall_sums_.reset(walls_.size());
    sums_ = ForceSums();
    const ForceContext ctx{dt_,
                           {domain_.periodic[0], domain_.periodic[1]},
                           {domain_.length(0), domain_.length(1)},
                           prm_.viscous_normal,
                           prm_.viscous_shear,
                           blend_active_ ? &blend_ : nullptr,
                           prm_.overlap_guard};
    std::visit(
      [&](auto &store) {
        using Law = std::decay_t<decltype(store.ball_law)>;
        if (prm_.track_energy)
          {
            // energy tracking: slip and dashpot dissipation every step (own instantiation,
            // so the default loops below are unchanged)
            if (diagnose)
              {
                compute_pair_forces<Law, true, true>(store, balls_, ctx, sums_);
                compute_wall_forces<Law, true, true>(store, balls_, walls_, wall_sums_, ctx, sums_);
              }
            else
              {
                compute_pair_forces<Law, false, true>(store, balls_, ctx, sums_);
                compute_wall_forces<Law, false, true>(
                  store, balls_, walls_, wall_sums_, ctx, sums_);
              }
            slip_work_local_ += sums_.slip_work;
            viscous_work_local_ += sums_.viscous_work;
          }
        else if (diagnose)
          {
            compute_pair_forces<Law, true>(store, balls_, ctx, sums_);
            compute_wall_forces<Law, true>(store, balls_, walls_, wall_sums_, ctx, sums_);
          }
        else
          {
            compute_pair_forces<Law, false>(store, balls_, ctx, sums_);
            compute_wall_forces<Law, false>(store, balls_, walls_, wall_sums_, ctx, sums_);
          }
      },
      stores_);
    std::visit([&](auto &bonds) { compute_bond_forces(bonds, diagnose); }, bond_stores_);
    if (sums_.overlap_i != ForceSums::none && guard_failure_.empty())
      report_overlap();

    // Wall reactions are sums over all ranks; needed every step by servo walls.
    const bool any_servo =
      std::any_of(walls_.begin(), walls_.end(), [](const Wall &w) { return w.servo; });
    if (!walls_.empty() && (diagnose || any_servo || prm_.track_energy))
      {
        WallSums global = wall_sums_;
        MPI_Allreduce(wall_sums_.values.data(),
                      global.values.data(),
                      static_cast<int>(global.values.size()),
                      MPI_INT64_T,
                      MPI_SUM,
                      comm_);
        for (std::size_t w = 0; w < walls_.size(); ++w)
          {
            walls_[w].force             = global.force(w);
            walls_[w].contact_stiffness = global.stiffness(w);
            walls_[w].contacts          = global.contacts(w);
          }
      }
  }

  void
  Simulation::report_overlap()
  {
    const auto   i    = static_cast<std::size_t>(sums_.overlap_i);
    const bool   wall = sums_.overlap_j < 0;
    const double r =
      wall ? balls_.radius[i] : std::min(balls_.radius[i], balls_.radius[sums_.overlap_j]);
    const std::string what =
      wall ? "ball " + std::to_string(balls_.id[i]) + " overlaps wall " +
               std::to_string(-1 - sums_.overlap_j) :
             "balls " + std::to_string(std::min(balls_.id[i], balls_.id[sums_.overlap_j])) +
               " and " + std::to_string(std::max(balls_.id[i], balls_.id[sums_.overlap_j])) +
               " overlap"; // smaller id first: the same line on any decomposition
    guard_failure_ = "step " + std::to_string(step_) + ": " + what + " by " + fmt(sums_.overlap) +
                     " m, more than " + fmt(prm_.overlap_guard) + " of the radius " + fmt(r) +
                     " m (Time stepping/overlap guard): the time step is too large (dt " +
                     fmt(dt_) + " s, critical " + fmt(dt_crit_) +
                     " s), the stiffness too low for the load, or an impact too fast";
  }

  void
  Simulation::integrate(const bool diagnose)
  {
    const double alpha   = prm_.local_damping;
    const double dt      = dt_;
    const Vec2   g       = prm_.gravity;
    const bool   energy  = prm_.track_energy;
    const double impact2 = prm_.impact_fraction > 0 ? prm_.impact_fraction * prm_.impact_fraction :
                                                      std::numeric_limits<double>::infinity();
    double       unbalanced = 0, kinetic = 0, damping = 0, vmax2 = 0, tether_energy = 0;
    long         free_balls = 0;
    for (std::size_t i = 0; i < balls_.n_owned; ++i)
      {
        const double       m      = balls_.mass[i];
        const Vec2         tether = balls_.tether_k[i] * (balls_.tether_x[i] - balls_.x[i]);
        const Vec2         F      = balls_.f[i] + balls_.f_ext[i] + m * g + tether;
        const Vec2         v0     = balls_.v[i];
        const double       w0     = balls_.omega[i];
        const std::uint8_t fix    = balls_.fixity[i];
        Vec2              &v      = balls_.v[i];
        Vec2               Fd     = Vec2::Zero();
        // Central differences with PFC local damping F_d = -alpha |F| sign(v) per dof.
        for (int d = 0; d < 2; ++d)
          if (!(fix & (d == 0 ? dof_x : dof_y)))
            {
              Fd[d] = -alpha * std::abs(F[d]) * sign(v[d]);
              v[d] += (F[d] + Fd[d]) / m * dt;
            }
        double       Md = 0;
        const double M  = balls_.moment[i];
        if (!(fix & dof_rotation))
          {
            Md = -alpha * std::abs(M) * sign(balls_.omega[i]);
            balls_.omega[i] += (M + Md) / balls_.inertia[i] * dt;
          }
        balls_.x[i] += v * dt;
        balls_.theta[i] += balls_.omega[i] * dt;
        // Guards: a non-finite force or a jump of more than a fraction of the radius in one
        // step means the run has gone unstable; stop while the output is still meaningful.
        if (!(std::isfinite(F.x()) && std::isfinite(F.y()) && std::isfinite(M)))
          guard_failure_ = "step " + std::to_string(step_) + ": the force on ball " +
                           std::to_string(balls_.id[i]) +
                           " is not finite: the run is unstable (time step " + fmt(dt) +
                           " s against a critical step " + fmt(dt_crit_) + " s?)";
        else if ((v * dt).squaredNorm() >
                 prm_.guard_fraction * prm_.guard_fraction * balls_.radius[i] * balls_.radius[i])
          guard_failure_ =
            "step " + std::to_string(step_) + ": ball " + std::to_string(balls_.id[i]) + " moved " +
            fmt((v * dt).norm()) + " m in one step, more than " + fmt(prm_.guard_fraction) +
            " of its radius " + fmt(balls_.radius[i]) +
            " m: the time step is too large for the stiffness (dt " + fmt(dt) + " s, critical " +
            fmt(dt_crit_) + " s) or an impact is too fast; lower Time stepping/safety factor";
        else if ((v * dt).squaredNorm() > impact2 * balls_.radius[i] * balls_.radius[i])
          // A ball this fast gains that much overlap with whatever it meets within one step
          // (hard case 4): stop before it does, rather than resolve an impact in one step.
          guard_failure_ = "step " + std::to_string(step_) + ": ball " +
                           std::to_string(balls_.id[i]) + " moved " + fmt((v * dt).norm()) +
                           " m in one step (speed " + fmt(v.norm()) + " m/s), more than " +
                           fmt(prm_.impact_fraction) + " of its radius " + fmt(balls_.radius[i]) +
                           " m: an impact too fast for the time step " + fmt(dt) +
                           " s (a contact would gain that overlap in one step); lower Time "
                           "stepping/time step or raise Time stepping/impact fraction";
        if (energy || diagnose)
          {
            const Vec2   vm = 0.5 * (v0 + v);
            const double wm = 0.5 * (w0 + balls_.omega[i]);
            damping += (Fd.dot(vm) + Md * wm) * dt;
            if (diagnose)
              {
                kinetic += 0.5 * m * vm.squaredNorm() + 0.5 * balls_.inertia[i] * wm * wm;
                if (balls_.tether_k[i] > 0)
                  tether_energy += 0.5 * tether.squaredNorm() / balls_.tether_k[i];
                Vec2 Fu = F;
                if (fix & dof_x)
                  Fu.x() = 0;
                if (fix & dof_y)
                  Fu.y() = 0;
                if ((fix & (dof_x | dof_y)) != (dof_x | dof_y))
                  {
                    unbalanced += Fu.norm();
                    ++free_balls;
                  }
                vmax2 = std::max(vmax2, v.squaredNorm());
              }
          }
      }
    if (energy)
      {
        double global = damping;
        MPI_Allreduce(&damping, &global, 1, MPI_DOUBLE, MPI_SUM, comm_);
        damping_work_ -= global;
      }
    // Every rank learns of a guard failure (one int per step; only when there is a failure
    // does it cost a message more).
    int bad = !guard_failure_.empty(), any_bad = bad;
    if (decomp_->n_ranks() > 1)
      MPI_Allreduce(&bad, &any_bad, 1, MPI_INT, MPI_MAX, comm_);
    if (any_bad)
      {
        // Every rank throws the message of the lowest failing rank (rank 0 prints it).
        std::string msg = guard_failure_;
        if (decomp_->n_ranks() > 1)
          {
            int rank = 0, src = 0;
            MPI_Comm_rank(comm_, &rank);
            const int mine = bad ? rank : decomp_->n_ranks();
            MPI_Allreduce(&mine, &src, 1, MPI_INT, MPI_MIN, comm_);
            int len = static_cast<int>(msg.size());
            MPI_Bcast(&len, 1, MPI_INT, src, comm_);
            msg.resize(len);
            MPI_Bcast(msg.data(), len, MPI_CHAR, src, comm_);
            if (rank != src)
              msg += " (on rank " + std::to_string(src) + ")";
          }
        throw GuardError(msg);
      }
    update_walls();
    decomp_->update_ghosts(balls_);
    ++step_;
    time_ += dt;

    if (diagnose)
      {
        double loc[5] = {unbalanced,
                         kinetic,
                         sums_.strain_energy + bond_energy_ + tether_energy,
                         sums_.contact_force + sums_.bond_force,
                         static_cast<double>(free_balls)};
        double glob[5];
        MPI_Allreduce(loc, glob, 5, MPI_DOUBLE, MPI_SUM, comm_);
        long owned_bonds = 0;
        std::visit(
          [&](const auto &bs) {
            for (const auto &b : bs.bonds)
              owned_bonds += b.i < balls_.n_owned;
          },
          bond_stores_);
        long lc[6] = {sums_.contacts,
                      static_cast<long>(balls_.n_owned),
                      owned_bonds,
                      cracks_local_[1],
                      cracks_local_[2],
                      sums_.bonds_apart},
             gc[6];
        MPI_Allreduce(lc, gc, 6, MPI_LONG, MPI_SUM, comm_);
        diag_.bonds          = gc[2];
        diag_.cracks_tension = gc[3];
        diag_.cracks_shear   = gc[4];
        double vmax          = 0;
        MPI_Allreduce(&vmax2, &vmax, 1, MPI_DOUBLE, MPI_MAX, comm_);
        diag_.step            = step_;
        diag_.time            = time_;
        diag_.balls           = gc[1];
        diag_.contacts        = gc[0];
        diag_.mean_unbalanced = glob[4] > 0 ? glob[0] / glob[4] : 0;
        // Mean force between touching or bonded pairs, bond forces included.
        const long pairs         = gc[0] + gc[5];
        diag_.mean_contact_force = pairs > 0 ? glob[3] / pairs : 0;
        diag_.unbalanced_ratio   = diag_.mean_contact_force > 0 ?
                                     diag_.mean_unbalanced / diag_.mean_contact_force :
                                     (diag_.mean_unbalanced > 0 ? 1.0 : 0.0);
        diag_.kinetic_energy     = glob[1];
        diag_.strain_energy      = glob[2];
        diag_.damping_work       = damping_work_;
        if (prm_.track_energy)
          {
            double el[3] = {slip_work_local_, viscous_work_local_, bond_break_local_}, eg[3];
            MPI_Allreduce(el, eg, 3, MPI_DOUBLE, MPI_SUM, comm_);
            diag_.boundary_work     = boundary_work_;
            diag_.slip_work         = eg[0];
            diag_.viscous_work      = eg[1];
            diag_.bond_break_energy = eg[2];
          }
        diag_.max_speed = std::sqrt(vmax);
      }
  }

  void
  Simulation::update_walls()
  {
    for (auto &w : walls_)
      {
        if (w.servo)
          {
            // REFERENCE.md 3.2: v = G (F_target - F_measured) along the inward normal.
            double speed;
            if (w.contact_stiffness > 0)
              speed =
                w.servo_alpha / (w.contact_stiffness * dt_) * (w.target_force - w.normal_force());
            else
              speed = w.max_speed;
            speed      = std::clamp(speed, -w.max_speed, w.max_speed);
            w.velocity = speed * w.inward_normal();
          }
        if (prm_.track_energy)
          // work of the walls on the balls over this step: the balls push with `force`
          // (exact fixed-point sum, the same on every rank), the wall moves by velocity dt
          boundary_work_ -= w.force.dot(w.velocity) * dt_;
        w.p0 += w.velocity * dt_;
        w.p1 += w.velocity * dt_;
      }
  }

  void
  Simulation::cycle(const std::uint64_t n)
  {
    for (std::uint64_t k = 0; k < n; ++k)
      {
        const bool diagnose = k + 1 == n;
        detect_contacts();
        compute_forces(diagnose);
        integrate(diagnose);
      }
  }

  std::vector<Balls::Record>
  Simulation::gather_balls() const
  {
    std::vector<Balls::Record> mine;
    mine.reserve(balls_.n_owned);
    for (std::size_t i = 0; i < balls_.n_owned; ++i)
      mine.push_back(balls_.record(i));
    int rank, size;
    MPI_Comm_rank(comm_, &rank);
    MPI_Comm_size(comm_, &size);
    const int        bytes = static_cast<int>(mine.size() * sizeof(Balls::Record));
    std::vector<int> counts(size), displs(size);
    MPI_Gather(&bytes, 1, MPI_INT, counts.data(), 1, MPI_INT, 0, comm_);
    std::vector<Balls::Record> all;
    if (rank == 0)
      {
        long total = 0;
        for (int p = 0; p < size; ++p)
          {
            displs[p] = static_cast<int>(total);
            total += counts[p];
          }
        all.resize(total / sizeof(Balls::Record));
      }
    MPI_Gatherv(
      mine.data(), bytes, MPI_BYTE, all.data(), counts.data(), displs.data(), MPI_BYTE, 0, comm_);
    std::sort(all.begin(), all.end(), [](const Balls::Record &a, const Balls::Record &b) {
      return a.id < b.id;
    });
    return all;
  }

  // Defined before its hot callers so that it is inlined into them.
  inline Vec2
  Simulation::minimum_image(Vec2 d) const
  {
    for (int c = 0; c < 2; ++c)
      if (domain_.periodic[c])
        {
          const double L = domain_.length(c);
          if (d[c] > 0.5 * L)
            d[c] -= L;
          else if (d[c] < -0.5 * L)
            d[c] += L;
        }
    return d;
  }

  template <typename Model>
  void
  Simulation::relink_bonds(BondStore<Model>                              &bs,
                           std::vector<typename BondStore<Model>::Keyed> &keyed)
  {
    bs.bonds.clear();
    bs.keys.clear();
    if (keyed.empty())
      return;
    std::sort(keyed.begin(), keyed.end(), [](const auto &l, const auto &r) {
      return l.first < r.first;
    });
    std::unordered_map<BallId, std::uint32_t> slot;
    slot.reserve(balls_.size());
    for (std::uint32_t i = 0; i < balls_.size(); ++i)
      slot.emplace(balls_.id[i], i); // owned balls come first and win
    for (std::size_t k = 0; k < keyed.size(); ++k)
      {
        if (k > 0 && keyed[k].first == keyed[k - 1].first)
          continue; // the same bond received twice
        const PairKey &key = keyed[k].first;
        const auto     a = slot.find(key.a), b = slot.find(key.b);
        const bool     own_a = a != slot.end() && a->second < balls_.n_owned;
        const bool     own_b = b != slot.end() && b->second < balls_.n_owned;
        if (!own_a && !own_b)
          continue; // another rank's bond
        if (a == slot.end() || b == slot.end())
          throw std::runtime_error("step " + std::to_string(step_) + ": the bond between balls " +
                                   std::to_string(key.a) + " and " + std::to_string(key.b) +
                                   " spans more than the ghost layer (" + fmt(reach_) +
                                   " m): a ball moved too far in one step");
        bs.bonds.push_back({a->second,
                            b->second,
                            keyed[k].second,
                            bond_section(bs.law,
                                         balls_.radius[a->second],
                                         balls_.radius[b->second],
                                         keyed[k].second)});
        bs.keys.push_back(key);
      }
  }

  void
  Simulation::link_pending_bonds()
  {
    std::visit(
      [this](auto &bs) {
        auto keyed = std::move(bs.pending);
        bs.pending.clear();
        relink_bonds(bs, keyed);
      },
      bond_stores_);
  }

  template <typename Model>
  void
  Simulation::compute_bond_forces(BondStore<Model> &bs, const bool diagnose)
  {
    bond_energy_ = 0;
    auto &bonds  = bs.bonds;
    if (bonds.empty())
      return;
    const Model               law        = bs.law; // a local: loop-invariant
    const double              dt         = dt_;
    bool                      any_broken = false;
    std::vector<std::uint8_t> broken;
    for (std::size_t k = 0; k < bonds.size(); ++k)
      {
        auto               &bd = bonds[k];
        const std::uint32_t i = bd.i, j = bd.j;
        const Vec2          d  = minimum_image(balls_.x[j] - balls_.x[i]);
        const double        ri = balls_.radius[i], rj = balls_.radius[j];
        const double        dist    = d.norm();
        const Vec2          n       = d * (1 / dist);
        const Vec2          t       = perp(n);
        const double        overlap = ri + rj - dist;
        const double        da = ri - 0.5 * overlap, db = rj - 0.5 * overlap;
        const Vec2          dv = balls_.v[j] - balls_.v[i];
        // Increments over the step on the mid-step frame (as for contacts, forces.h).
        const Vec2   dh   = d - (0.5 * dt) * dv;
        const Vec2   nh   = dh * (1 / dh.norm());
        const double du_n = -dv.dot(nh) * dt;
        const double du_s = (dv.dot(perp(nh)) - (balls_.omega[i] * da + balls_.omega[j] * db)) * dt;
        const double dth  = (balls_.omega[j] - balls_.omega[i]) * dt;
        const BondMotion motion{ri, rj, overlap, du_n, du_s, dth};
        // A crack is recorded once, by the owner of the ball with the smaller id (slot i);
        // its strain energy (this step's state) vanishes with it.
        const bool gone = law.step(bd.sec, motion, bd.s, [&](const BondBreak &c) {
          if (i < balls_.n_owned)
            {
              Vec2 xc = balls_.x[i] + (ri - 0.5 * overlap) * n;
              if (c.offset != 0)
                xc += c.offset * t;
              cracks_.push_back({step_,
                                 time_,
                                 xc.x(),
                                 xc.y(),
                                 std::atan2(t.y(), t.x()),
                                 c.length,
                                 c.mode,
                                 balls_.id[i],
                                 balls_.id[j]});
              ++cracks_local_[static_cast<int>(c.mode)];
              bond_break_local_ += c.energy;
            }
        });
        if (gone)
          {
            if (broken.empty())
              broken.assign(bonds.size(), 0);
            broken[k]  = 1;
            any_broken = true;
            if constexpr (Model::holds_pair)
              {
                // The pair goes back to the contact law at the next step's rebuild, as a
                // fresh contact (PFC keeps a broken contact bond's shear force, up to the
                // friction limit; here it starts from zero). In this step it already has the
                // contact's normal force: a step without it in a compressed pair made energy
                // (measured: 1 % of the platen work in the avalanche case).
                contact_released_ = true;
                if (overlap > 0)
                  {
                    const double kc = law.released_normal_stiffness();
                    const double w  = blend_active_ ? blend_.weight(balls_.x[i], balls_.x[j]) : 1.0;
                    const Vec2   F  = (w * kc * overlap) * n;
                    balls_.f[j] += F;
                    balls_.f[i] -= F;
                    // and its spring's energy (the pair is in no contact list until then)
                    if (diagnose && i < balls_.n_owned)
                      bond_energy_ += w * 0.5 * kc * overlap * overlap;
                  }
              }
            continue;
          }
        // In an overlap band the bond's force is weighted like a contact's (forces.h).
        const double w  = blend_active_ ? blend_.weight(balls_.x[i], balls_.x[j]) : 1.0;
        const double fs = w * bd.s.fs, m = w * bd.s.m;
        const Vec2   F = (w * bd.s.fn) * n + fs * t;
        balls_.f[j] += F;
        balls_.f[i] -= F;
        balls_.moment[i] -= da * fs + m;
        balls_.moment[j] += m - db * fs;
        if (diagnose && i < balls_.n_owned)
          {
            if constexpr (Model::holds_pair)
              {
                // a bond that holds its pair is a contact (PFC counts a contact bond in the
                // unbalanced-force ratio)
                sums_.contact_force += std::abs(w) * std::hypot(bd.s.fn, bd.s.fs);
                ++sums_.contacts;
              }
            else
              {
                // The force between the pair is the contact's and the bond's together (PFC's
                // contact force of a bonded contact): the unbalanced-force ratio's mean force
                // takes both (|F_c| + |F_b|, the bond's alone for balls apart).
                sums_.bond_force += std::abs(w) * std::hypot(bd.s.fn, bd.s.fs);
                sums_.bonds_apart += !(overlap > 0);
              }
            bond_energy_ += w * law.stored_energy(ri, rj, bd.s);
          }
      }
    if (any_broken)
      {
        std::size_t keep = 0;
        for (std::size_t k = 0; k < bonds.size(); ++k)
          if (!broken[k])
            {
              bonds[keep]   = bonds[k];
              bs.keys[keep] = bs.keys[k];
              ++keep;
            }
        bonds.resize(keep);
        bs.keys.resize(keep);
      }
  }

  void
  check_bond_settings(const ParallelBondLaw &law,
                      const BondStrengths   &strengths,
                      const double           gap,
                      const bool             contact)
  {
    if (!contact)
      {
        require_positive("Bonds/modulus", law.modulus);
        require_positive("Bonds/stiffness ratio", law.stiffness_ratio);
      }
    require_positive("Bonds/radius multiplier", law.radius_multiplier);
    require_non_negative("Bonds/tensile strength mean", strengths.tensile_mean);
    require_non_negative("Bonds/tensile strength std", strengths.tensile_std);
    require_non_negative("Bonds/shear strength mean", strengths.shear_mean);
    require_non_negative("Bonds/shear strength std", strengths.shear_std);
    require_non_negative("Bonds/gap", gap);
    require_non_negative("Bonds/grain size", strengths.grains.size);
    require_positive("Bonds/grain strength factor", strengths.grains.strength_factor);
  }

  void
  check_bond_settings(const FlatJointLaw &law, const BondStrengths &strengths, const double gap)
  {
    require_positive("Bonds/modulus", law.modulus);
    require_positive("Bonds/stiffness ratio", law.stiffness_ratio);
    if (law.elements < 1 || law.elements > FlatJointLaw::max_elements)
      throw InputError("Bonds/elements: must be between 1 and " +
                       std::to_string(FlatJointLaw::max_elements) + ", got " +
                       std::to_string(law.elements));
    require_positive("Bonds/radius multiplier", law.radius_multiplier);
    if (!(law.friction_angle >= 0 && law.friction_angle < 0.5 * M_PI))
      throw InputError("Bonds/friction angle: must be in [0, 90) degrees, got " +
                       fmt(law.friction_angle * 180 / M_PI));
    require_non_negative("Bonds/residual friction", law.friction);
    if (!(law.slit_fraction >= 0 && law.slit_fraction <= 1))
      throw InputError("Bonds/slit fraction: must be in [0, 1], got " + fmt(law.slit_fraction));
    if (!(law.gapped_fraction >= 0 && law.gapped_fraction <= 1))
      throw InputError("Bonds/gapped fraction: must be in [0, 1], got " + fmt(law.gapped_fraction));
    require_non_negative("Bonds/gap ratio", law.gap_ratio);
    ParallelBondLaw strength_only;
    strength_only.radius_multiplier = law.radius_multiplier;
    check_bond_settings(strength_only, strengths, gap, true);
  }

  long
  Simulation::install_contact_bonds(const double         radius_multiplier,
                                    const BondStrengths &strengths,
                                    const double         gap)
  {
    ParallelBondLaw section;
    section.radius_multiplier = radius_multiplier;
    check_bond_settings(section, strengths, gap, true);
    const auto *store = std::get_if<ContactStore<LinearLaw>>(&stores_);
    if (store == nullptr)
      throw InputError("Bonds/type = contact: contact bonds need the linear contact law "
                       "(Contact/model = linear)");
    return install_bonds(ContactBondLaw{store->ball_law.kn, store->ball_law.ks, radius_multiplier},
                         strengths,
                         gap);
  }

  long
  Simulation::install_bonds(const BondModel     &model,
                            const BondStrengths &strengths,
                            const double         gap)
  {
    if (model.index() != bond_stores_.index())
      {
        if (!std::visit([](const auto &bs) { return bs.empty(); }, bond_stores_))
          throw InputError("Bonds/type = " + dem::bond_model_name(model) +
                           ": the scene already has " + bond_model_name() + " bonds");
        emplace_alternative(bond_stores_, model.index());
      }
    return std::visit(
      [&](auto &bs) {
        using Model = std::decay_t<decltype(bs.law)>;
        bs.law      = std::get<Model>(model);
        return install_bond_states(bs, strengths, gap);
      },
      bond_stores_);
  }

  template <typename Model>
  long
  Simulation::install_bond_states(BondStore<Model>    &bs,
                                  const BondStrengths &strengths,
                                  const double         gap)
  {
    if (gap > skin_)
      throw InputError("Bonds/gap: must not exceed the Verlet skin " + fmt(skin_) + " m");
    const Grains       &grains = strengths.grains;
    const BondStrengths inside = strengths.inside_grain();
    long                n_inside = 0;
    std::visit(
      [&](const auto &store) {
        for (std::size_t k = 0; k < store.pairs.size(); ++k)
          {
            const auto &p = store.pairs[k];
            if (p.j >= balls_.n_owned && !(balls_.id[p.i] < balls_.id[p.j]))
              continue; // the owner of the smaller id installs a shared bond
            const Vec2   d     = minimum_image(balls_.x[p.j] - balls_.x[p.i]);
            const double reach = balls_.radius[p.i] + balls_.radius[p.j] + gap;
            if (d.squaredNorm() > reach * reach)
              continue;
            const PairKey key = store.keys[k];
            // Strengths from a stream seeded by the pair: the same on any decomposition.
            Random rng(strengths.seed * 0x9e3779b97f4a7c15ULL ^
                       (static_cast<std::uint64_t>(key.a) * 0xbf58476d1ce4e5b9ULL) ^
                       static_cast<std::uint64_t>(key.b));
            // The pair as the bond finds it (a model that takes over the contact starts from
            // its forces; fn and fs do not change sign when the pair's order is swapped).
            BondedPair pair;
            pair.overlap = balls_.radius[p.i] + balls_.radius[p.j] - d.norm();
            pair.ra      = balls_.radius[p.i];
            pair.rb      = balls_.radius[p.j];
            if (pair.overlap > 0)
              {
                pair.fn = contact_normal_force(store.ball_law, p.s, pair.overlap);
                pair.fs = contact_shear_force(store.ball_law, p.s);
              }
            // The grain of each centre (b's unwrapped, so a periodic image counts as itself).
            const bool same_grain =
              grains.on() && grains.grain_of(balls_.x[p.i]) == grains.grain_of(balls_.x[p.i] + d);
            n_inside += same_grain;
            bs.pending.emplace_back(key, bs.law.install(rng, same_grain ? inside : strengths, pair));
          }
      },
      stores_);
    MPI_Allreduce(&n_inside, &bonds_inside_grains_, 1, MPI_LONG, MPI_SUM, comm_);
    // Installed bonds are exchanged like the history of migrating balls: both ranks that
    // share a bond must hold it. Simplest: send every new bond to both neighbours.
    using KeyedBond = typename BondStore<Model>::Keyed;
    if (decomp_->n_ranks() > 1)
      {
        std::vector<char> out;
        for (const auto &kb : bs.pending)
          append_bytes(out, kb);
        int size;
        MPI_Comm_size(comm_, &size);
        std::vector<int> counts(size), displs(size);
        const int        n = static_cast<int>(out.size());
        MPI_Allgather(&n, 1, MPI_INT, counts.data(), 1, MPI_INT, comm_);
        long total = 0;
        for (int p = 0; p < size; ++p)
          {
            displs[p] = static_cast<int>(total);
            total += counts[p];
          }
        std::vector<char> all(total);
        MPI_Allgatherv(
          out.data(), n, MPI_BYTE, all.data(), counts.data(), displs.data(), MPI_BYTE, comm_);
        bs.pending.clear();
        for (std::size_t pos = 0; pos + sizeof(KeyedBond) <= all.size(); pos += sizeof(KeyedBond))
          {
            KeyedBond kb;
            std::memcpy(static_cast<void *>(&kb), all.data() + pos, sizeof kb);
            bs.pending.push_back(kb);
          }
      }
    // every rank holds the full list of new bonds now
    const long total = static_cast<long>(bs.pending.size());
    need_rebuild_    = true;
    detect_contacts(); // relinks the bonds and updates the critical step
    return total;
  }

  std::vector<Crack>
  Simulation::gather_cracks() const
  {
    int rank, size;
    MPI_Comm_rank(comm_, &rank);
    MPI_Comm_size(comm_, &size);
    const int        bytes = static_cast<int>(cracks_.size() * sizeof(Crack));
    std::vector<int> counts(size), displs(size);
    MPI_Gather(&bytes, 1, MPI_INT, counts.data(), 1, MPI_INT, 0, comm_);
    std::vector<Crack> all;
    if (rank == 0)
      {
        long total = 0;
        for (int p = 0; p < size; ++p)
          {
            displs[p] = static_cast<int>(total);
            total += counts[p];
          }
        all.resize(total / sizeof(Crack));
      }
    MPI_Gatherv(cracks_.data(),
                bytes,
                MPI_BYTE,
                all.data(),
                counts.data(),
                displs.data(),
                MPI_BYTE,
                0,
                comm_);
    std::sort(all.begin(), all.end(), [](const Crack &a, const Crack &b) {
      return a.step < b.step ||
             (a.step == b.step &&
              (a.ball_a < b.ball_a || (a.ball_a == b.ball_a && a.ball_b < b.ball_b)));
    });
    return all;
  }

  std::vector<BondRecord>
  Simulation::gather_bonds() const
  {
    // A bond shared by two ranks is held by both; the owner of its smaller id (slot i) sends it.
    std::vector<BondRecord> mine;
    std::visit(
      [&](const auto &bs) {
        for (std::size_t k = 0; k < bs.bonds.size(); ++k)
          if (bs.bonds[k].i < balls_.n_owned)
            mine.push_back({bs.keys[k].a,
                            bs.keys[k].b,
                            bs.bonds[k].s.fn,
                            bs.bonds[k].s.fs,
                            bs.bonds[k].s.m,
                            section_radius(bs.bonds[k].sec)});
      },
      bond_stores_);
    int rank, size;
    MPI_Comm_rank(comm_, &rank);
    MPI_Comm_size(comm_, &size);
    const int        bytes = static_cast<int>(mine.size() * sizeof(BondRecord));
    std::vector<int> counts(size), displs(size);
    MPI_Gather(&bytes, 1, MPI_INT, counts.data(), 1, MPI_INT, 0, comm_);
    std::vector<BondRecord> all;
    if (rank == 0)
      {
        long total = 0;
        for (int p = 0; p < size; ++p)
          {
            displs[p] = static_cast<int>(total);
            total += counts[p];
          }
        all.resize(total / sizeof(BondRecord));
      }
    MPI_Gatherv(
      mine.data(), bytes, MPI_BYTE, all.data(), counts.data(), displs.data(), MPI_BYTE, 0, comm_);
    std::sort(all.begin(), all.end(), [](const BondRecord &l, const BondRecord &r) {
      return l.a < r.a || (l.a == r.a && l.b < r.b);
    });
    return all;
  }

  void
  Simulation::scale_radii(const double factor)
  {
    require_positive("radius scale factor", factor);
    scale_radii([factor](const Balls::Record &, int) { return factor; });
  }

  void
  Simulation::scale_radii(const std::function<double(const Balls::Record &, int)> &factor)
  {
    const std::vector<int> counts = contact_counts();
    double                 local = 0, global = 0;
    for (std::size_t i = 0; i < balls_.n_owned; ++i)
      {
        const double f = factor(balls_.record(i), counts[i]);
        balls_.radius[i] *= f;
        balls_.mass[i] *= f * f;
        balls_.inertia[i] *= f * f * f * f;
        local = std::max(local, balls_.radius[i]);
      }
    MPI_Allreduce(&local, &global, 1, MPI_DOUBLE, MPI_MAX, comm_);
    if (2 * global + skin_ > reach_ * (1 + 1e-12))
      throw InputError("radius expansion: the radii grow beyond the largest radius the "
                       "decomposition was set up for (SimulationParameters::max_radius)");
    // Ghost copies get the new radii at the rebuild that follows.
    need_rebuild_ = true;
    detect_contacts();
  }

  std::vector<int>
  Simulation::contact_counts() const
  {
    std::vector<int> n(balls_.n_owned, 0);
    std::visit(
      [&](const auto &store) {
        for (const auto &p : store.pairs)
          {
            const Vec2   d = minimum_image(balls_.x[p.j] - balls_.x[p.i]);
            const double r = balls_.radius[p.i] + balls_.radius[p.j];
            if (d.squaredNorm() < r * r)
              {
                ++n[p.i];
                if (p.j < balls_.n_owned)
                  ++n[p.j];
              }
          }
        for (const auto &p : store.wall_pairs)
          {
            Vec2 nw;
            if (walls_[p.wall].distance(balls_.x[p.i], nw) < balls_.radius[p.i])
              ++n[p.i];
          }
      },
      stores_);
    // A bond that holds its pair (an intact contact bond) is a contact (in tension too); its
    // pair is not in the list.
    std::visit(
      [&](const auto &bs) {
        if constexpr (std::decay_t<decltype(bs)>::holds_pair)
          for (const auto &b : bs.bonds)
            for (const std::uint32_t e : {b.i, b.j})
              if (e < balls_.n_owned)
                ++n[e];
      },
      bond_stores_);
    return n;
  }

  void
  Simulation::remove_owned(const std::vector<char> &remove, const bool keep_history)
  {
    if (keep_history)
      {
        // remove_balls rebuilt before it flagged the slots (a rebuild migrates balls and
        // renumbers slots): every ball is on its owner, so the rebuild that follows the
        // removal migrates nothing and the kept histories (not attached to slots) stay valid.
        std::vector<BallId> mine;
        for (std::size_t i = 0; i < balls_.n_owned; ++i)
          if (remove[i])
            mine.push_back(balls_.id[i]);
        int              n_mine = static_cast<int>(mine.size());
        std::vector<int> counts(decomp_->n_ranks()), offsets(decomp_->n_ranks() + 1, 0);
        MPI_Allgather(&n_mine, 1, MPI_INT, counts.data(), 1, MPI_INT, comm_);
        for (int r = 0; r < decomp_->n_ranks(); ++r)
          offsets[r + 1] = offsets[r] + counts[r];
        std::vector<BallId> gone(offsets.back());
        MPI_Allgatherv(mine.data(),
                       n_mine,
                       MPI_INT64_T,
                       gone.data(),
                       counts.data(),
                       offsets.data(),
                       MPI_INT64_T,
                       comm_);
        std::sort(gone.begin(), gone.end());
        auto is_gone = [&](BallId id) { return std::binary_search(gone.begin(), gone.end(), id); };
        std::visit(
          [&](auto &store) {
            for (std::size_t k = 0; k < store.pairs.size(); ++k)
              if (!is_gone(store.keys[k].a) && !is_gone(store.keys[k].b))
                store.pending.push_back({store.keys[k], store.pairs[k].s});
            for (const auto &w : store.wall_pairs)
              if (w.i < balls_.n_owned && !remove[w.i])
                store.pending.push_back(
                  {PairKey{-1 - static_cast<BallId>(w.wall), balls_.id[w.i]}, w.s});
          },
          stores_);
        std::visit(
          [&](auto &bs) {
            for (std::size_t k = 0; k < bs.bonds.size(); ++k)
              if (!is_gone(bs.keys[k].a) && !is_gone(bs.keys[k].b))
                bs.pending.emplace_back(bs.keys[k], bs.bonds[k].s);
          },
          bond_stores_);
      }
    balls_.clear_ghosts();
    std::size_t keep = 0;
    for (std::size_t i = 0; i < balls_.n_owned; ++i)
      if (!remove[i])
        {
          if (keep != i)
            balls_.move(i, keep);
          ++keep;
        }
    balls_.n_owned = keep;
    balls_.resize(keep);
    // Without keep_history every contact and bond is dropped and the next rebuild starts
    // them afresh (specimen genesis, before bonds exist); with it the histories of the pairs
    // between remaining balls were saved above and are merged at the rebuild.
    std::visit(
      [](auto &store) {
        store.pairs.clear();
        store.keys.clear();
        store.wall_pairs.clear();
      },
      stores_);
    std::visit(
      [](auto &bs) {
        bs.bonds.clear();
        bs.keys.clear();
      },
      bond_stores_);
    x_at_build_.assign(balls_.x.begin(), balls_.x.begin() + balls_.n_owned);
    need_rebuild_ = true;
    detect_contacts();
  }

  Eigen::Matrix2d
  Simulation::average_stress(const Vec2 &lo, const Vec2 &hi) const
  {
    return average_stress(
      [&](const Vec2 &xc) {
        return !(xc.x() < lo.x() || xc.x() > hi.x() || xc.y() < lo.y() || xc.y() > hi.y());
      },
      (hi.x() - lo.x()) * (hi.y() - lo.y()));
  }

  std::vector<Simulation::Motion>
  Simulation::owned_motion() const
  {
    std::vector<Motion> m(balls_.n_owned);
    for (std::size_t i = 0; i < balls_.n_owned; ++i)
      m[i] = {balls_.id[i], balls_.v[i], balls_.omega[i]};
    return m;
  }

  void
  Simulation::restore_motion(const std::vector<Motion> &kept, const bool reordered)
  {
    if (!reordered)
      {
        for (std::size_t i = 0; i < balls_.n_owned; ++i)
          {
            balls_.v[i]     = kept[i].v;
            balls_.omega[i] = kept[i].omega;
          }
        return;
      }
    // The rebuild in between migrated and renumbered the balls: every rank looks its balls up
    // by id in the motions of all ranks.
    int size;
    MPI_Comm_size(comm_, &size);
    const int        bytes = static_cast<int>(kept.size() * sizeof(Motion));
    std::vector<int> counts(size), displs(size);
    MPI_Allgather(&bytes, 1, MPI_INT, counts.data(), 1, MPI_INT, comm_);
    long total = 0;
    for (int p = 0; p < size; ++p)
      {
        displs[p] = static_cast<int>(total);
        total += counts[p];
      }
    std::vector<Motion> all(total / sizeof(Motion));
    MPI_Allgatherv(
      kept.data(), bytes, MPI_BYTE, all.data(), counts.data(), displs.data(), MPI_BYTE, comm_);
    std::sort(all.begin(), all.end(), [](const Motion &l, const Motion &r) { return l.id < r.id; });
    for (std::size_t i = 0; i < balls_.n_owned; ++i)
      {
        const auto it =
          std::lower_bound(all.begin(), all.end(), balls_.id[i], [](const Motion &m, BallId id) {
            return m.id < id;
          });
        if (it == all.end() || it->id != balls_.id[i])
          throw std::logic_error("restore_motion: ball " + std::to_string(balls_.id[i]) +
                                 " has no kept velocity");
        balls_.v[i]     = it->v;
        balls_.omega[i] = it->omega;
      }
  }

  void
  Simulation::refresh_forces()
  {
    // The forces of the current positions: no increment (the laws take theirs from v dt).
    // The velocities are kept by ball, not by slot: a pending rebuild (after a restart, a
    // removal, a change of tethers) migrates and renumbers the balls in between.
    const std::vector<Motion> kept = owned_motion();
    std::fill(balls_.v.begin(), balls_.v.begin() + balls_.n_owned, Vec2::Zero());
    std::fill(balls_.omega.begin(), balls_.omega.begin() + balls_.n_owned, 0.0);
    decomp_->update_ghosts(balls_);
    const bool reordered = rebuild_due();
    detect_contacts();
    compute_forces(false);
    restore_motion(kept, reordered);
    decomp_->update_ghosts(balls_);
  }

  void
  Simulation::displace(const std::function<Vec2(const Balls::Record &)> &du)
  {
    // The laws take their increments from the half-step velocity (x_n - x_{n-1}) / dt: set it
    // to du / dt for the force evaluation, then integrate with the kept velocities (kept by
    // ball: a displacement beyond half the skin, or a pending rebuild, migrates and renumbers
    // the balls before the forces).
    const std::size_t         n    = balls_.n_owned;
    const std::vector<Motion> kept = owned_motion();
    for (std::size_t i = 0; i < n; ++i)
      {
        const Vec2 d = du(balls_.record(i));
        balls_.x[i] += d;
        balls_.v[i] = d / dt_;
        // A tethered ball takes its anchor along: the tie keeps its force (the coupling
        // re-anchors it at the next exchange). A stale anchor would pull the ball back with
        // k |d| in one step (measured: band bonds broken at every installation jump).
        if (balls_.tether_k[i] > 0)
          balls_.tether_x[i] += d;
      }
    decomp_->update_ghosts(balls_);
    const bool reordered = rebuild_due();
    detect_contacts();
    compute_forces(true);
    restore_motion(kept, reordered);
    integrate(true);
  }

  namespace
  {
    /// Sum of 2x2 terms over all ranks in fixed point (a quantum of 2^-40 of the largest term
    /// on any rank): the result does not depend on the order of the terms, i.e. on the
    /// decomposition.
    Eigen::Matrix2d
    fixed_point_sum(const std::vector<Eigen::Matrix2d> &terms, MPI_Comm comm)
    {
      double big = 0, gbig = 0;
      for (const auto &t : terms)
        big = std::max(big, t.cwiseAbs().maxCoeff());
      MPI_Allreduce(&big, &gbig, 1, MPI_DOUBLE, MPI_MAX, comm);
      if (!(gbig > 0) || !std::isfinite(gbig))
        return Eigen::Matrix2d::Zero();
      const double q      = std::ldexp(1.0, std::ilogb(gbig) - 40); // a power of two: exact scaling
      std::int64_t loc[4] = {0, 0, 0, 0}, glob[4];
      for (const auto &t : terms)
        for (int k = 0; k < 4; ++k)
          loc[k] += std::llround(t(k / 2, k % 2) / q);
      MPI_Allreduce(loc, glob, 4, MPI_INT64_T, MPI_SUM, comm);
      Eigen::Matrix2d out;
      out << glob[0] * q, glob[1] * q, glob[2] * q, glob[3] * q;
      return out;
    }
  } // namespace

  template <typename Visit>
  void
  Simulation::visit_pair_forces(Visit &&visit) const
  {
    std::visit(
      [&](const auto &store) {
        const auto &law = store.ball_law;
        for (const auto &p : store.pairs)
          {
            if (!(p.j < balls_.n_owned || balls_.id[p.i] < balls_.id[p.j]))
              continue; // count a shared pair once
            const Vec2   d    = minimum_image(balls_.x[p.j] - balls_.x[p.i]);
            const double r    = balls_.radius[p.i] + balls_.radius[p.j];
            const double dist = d.norm();
            if (!(dist < r))
              continue;
            // The force of the last step is not stored per pair; rebuild it from the law's
            // state: F = fn n + fs t with fn from the overlap (linear) or the state.
            const Vec2   n  = d / dist;
            const double fn = contact_normal_force(law, p.s, r - dist);
            const double fs = contact_shear_force(law, p.s);
            visit(p.i, p.j, d, Vec2(fn * n + fs * perp(n)));
          }
      },
      stores_);
    std::visit(
      [&](const auto &bs) {
        for (const auto &b : bs.bonds)
          {
            if (!(b.i < balls_.n_owned))
              continue; // a bond is owned once
            const Vec2 d = minimum_image(balls_.x[b.j] - balls_.x[b.i]);
            const Vec2 n = d.normalized();
            visit(b.i, b.j, d, Vec2(b.s.fn * n + b.s.fs * perp(n)));
          }
      },
      bond_stores_);
  }

  Eigen::Matrix2d
  Simulation::average_stress(const std::function<bool(const Vec2 &)> &inside,
                             const double                             area) const
  {
    // Love-Weber: sigma_ij = (1/A) sum_c x_c,i f_c,j with the branch vector: for a pair the sum
    // over its two balls is (x_b - x_a) (x) F_on_b. Compression gives negative values here.
    // The terms are summed in fixed point (a quantum of 2^-40 of the largest term over all
    // ranks), so that the sum does not depend on the order, i.e. on the decomposition: the
    // coupling steers the zone by this stress, and a last-bit difference between rank counts
    // grows into a different packing (measured before: 1 and 2 ranks 1e-5 apart after 2300
    // steps). Each term is the same on any decomposition (a shared pair is counted once, its
    // branch vector and force flip sign together).
    std::vector<Eigen::Matrix2d> terms;
    visit_pair_forces([&](std::size_t i, std::size_t j, const Vec2 &d, const Vec2 &F) {
      const double r = balls_.radius[i] + balls_.radius[j], dist = d.norm();
      const Vec2   xc = balls_.x[i] + (balls_.radius[i] - 0.5 * (r - dist)) * (d / dist);
      if (inside(xc))
        terms.push_back(-d * F.transpose());
    });
    return fixed_point_sum(terms, comm_) / area;
  }

  Simulation::BallStress
  Simulation::ball_stress(const std::function<bool(const Vec2 &)> &inside) const
  {
    // Each pair's two halves (x_c - x_a) (x) F_on_a go to the balls whose centres are inside,
    // ghosts included (visit_pair_forces sees a pair once over all ranks).
    std::vector<Eigen::Matrix2d> terms;
    visit_pair_forces([&](std::size_t i, std::size_t j, const Vec2 &d, const Vec2 &F) {
      const double r = balls_.radius[i] + balls_.radius[j], dist = d.norm();
      const Vec2   ci = (balls_.radius[i] - 0.5 * (r - dist)) * (d / dist); // x_c - x_i
      if (inside(balls_.x[i]))
        terms.push_back(-ci * F.transpose());
      if (inside(balls_.x[j]))
        terms.push_back((ci - d) * F.transpose());
    });
    Eigen::Matrix2d              v = Eigen::Matrix2d::Zero();
    std::vector<Eigen::Matrix2d> vols;
    for (std::size_t i = 0; i < balls_.n_owned; ++i)
      if (inside(balls_.x[i]))
        {
          v(0, 0) = M_PI * balls_.radius[i] * balls_.radius[i];
          vols.push_back(v);
        }
    BallStress out;
    out.moment = fixed_point_sum(terms, comm_);
    out.volume = fixed_point_sum(vols, comm_)(0, 0);
    return out;
  }

  Vec2
  Simulation::contact_force(const BallId id) const
  {
    double mine[2] = {0, 0}, sum[2];
    for (std::size_t i = 0; i < balls_.n_owned; ++i)
      if (balls_.id[i] == id)
        {
          mine[0] = balls_.f[i].x();
          mine[1] = balls_.f[i].y();
        }
    MPI_Allreduce(mine, sum, 2, MPI_DOUBLE, MPI_SUM, comm_);
    return Vec2(sum[0], sum[1]);
  }

  void
  Simulation::set_external_force(const BallId id, const Vec2 &f)
  {
    for (auto &b : pending_)
      if (b.id == id)
        b.f_ext = f;
    for (std::size_t i = 0; i < balls_.n_owned; ++i)
      if (balls_.id[i] == id)
        balls_.f_ext[i] = f;
  }

  void
  Simulation::prescribe_velocity(const BallId       id,
                                 const std::uint8_t dofs,
                                 const Vec2        &v,
                                 const double       omega)
  {
    auto apply = [&](std::uint8_t &fix, Vec2 &vel, double &om) {
      fix |= dofs;
      if (dofs & dof_x)
        vel.x() = v.x();
      if (dofs & dof_y)
        vel.y() = v.y();
      if (dofs & dof_rotation)
        om = omega;
    };
    if (!setup_done_)
      {
        for (auto &b : pending_)
          if (b.id == id)
            apply(b.fixity, b.v, b.omega);
        return;
      }
    for (std::size_t i = 0; i < balls_.n_owned; ++i)
      if (balls_.id[i] == id)
        apply(balls_.fixity[i], balls_.v[i], balls_.omega[i]);
  }
  // ---- Creep time stepping (dem/creep.h)

  void
  Simulation::advance_creep(const double dt)
  {
    std::visit(
      [&](auto &store) {
        if (!creeps(store.ball_law))
          return;
        const ContactCreepStep ball = creep_step_of(store.ball_law, dt);
        const ContactCreepStep wall = creep_step_of(store.wall_law, dt);
        for (auto &p : store.pairs)
          creep_contact(ball, p.s);
        for (auto &p : store.wall_pairs)
          creep_contact(wall, p.s);
      },
      stores_);
    // Stress corrosion of the bonds at their present forces, and the creep of viscous bonds
    // at the forces of the start of the step (every rank that holds a bond advances it
    // alike: the same state and step).
    bool viscous = false;
    with_viscous_bonds(bond_stores_, [&](const auto &, const auto &) { viscous = true; });
    if (!viscous)
      with_corroding_bonds(bond_stores_, [&](const auto &law, auto &bonds) {
        for (auto &b : bonds)
          law.corrode(balls_.radius[b.i], balls_.radius[b.j], dt, b.sec, b.s);
      });
    else
      with_viscous_bonds(bond_stores_, [&](const auto &law, auto &bonds) {
        const auto c = law.creep_step(dt);
        for (auto &b : bonds)
          {
            const auto start = b.s;
            if (law.corrodes())
              law.corrode(balls_.radius[b.i], balls_.radius[b.j], dt, b.sec, b.s);
            law.creep(c, b.sec, b.s, start);
          }
      });
    time_ += dt;
  }

  double
  Simulation::max_corrosion_step(const double fraction) const
  {
    double local = HUGE_VAL;
    with_corroding_bonds(bond_stores_, [&](const auto &law, const auto &bonds) {
      for (const auto &b : bonds)
        local = std::min(local, law.corrosion_step(b.sec, b.s, fraction));
    });
    double global = local;
    MPI_Allreduce(&local, &global, 1, MPI_DOUBLE, MPI_MIN, comm_);
    return global;
  }

  long
  Simulation::corroding_bonds() const
  {
    long local = 0;
    with_corroding_bonds(bond_stores_, [&](const auto &law, const auto &bonds) {
      for (const auto &b : bonds)
        if (b.i < balls_.n_owned)
          local += law.corroding(b.sec, b.s);
    });
    long global = local;
    MPI_Allreduce(&local, &global, 1, MPI_LONG, MPI_SUM, comm_);
    return global;
  }

  bool
  Simulation::bonds_creep() const
  {
    bool on = false;
    with_viscous_bonds(bond_stores_, [&](const auto &, const auto &) { on = true; });
    return on;
  }

  bool
  Simulation::bonds_corrode() const
  {
    bool on = false;
    with_corroding_bonds(bond_stores_, [&](const auto &, const auto &) { on = true; });
    return on;
  }

  void
  Simulation::settle_viscous_units()
  {
    std::visit(
      [&](auto &store) {
        if (!creeps(store.ball_law))
          return;
        const ContactCreepStep ball = creep_step_of(store.ball_law, 1.0);
        const ContactCreepStep wall = creep_step_of(store.wall_law, 1.0);
        for (auto &p : store.pairs)
          settle_contact(ball, p.s);
        for (auto &p : store.wall_pairs)
          settle_contact(wall, p.s);
      },
      stores_);
    with_viscous_bonds(bond_stores_, [&](const auto &law, auto &bonds) {
      for (auto &b : bonds)
        law.settle(b.sec, b.s);
    });
  }

  double
  Simulation::max_creep_drop(const double dt, const bool losses_only) const
  {
    double local = 0;
    std::visit(
      [&](const auto &store) {
        if (!creeps(store.ball_law))
          return;
        const ContactCreepStep ball = creep_step_of(store.ball_law, dt);
        const ContactCreepStep wall = creep_step_of(store.wall_law, dt);
        for (const auto &p : store.pairs)
          local = std::max(local, contact_creep_drop(ball, p.s, losses_only));
        for (const auto &p : store.wall_pairs)
          local = std::max(local, contact_creep_drop(wall, p.s, losses_only));
      },
      stores_);
    with_viscous_bonds(bond_stores_, [&](const auto &law, const auto &bonds) {
      const auto c = law.creep_step(dt);
      for (const auto &b : bonds)
        local = std::max(local, viscous_element_drop(law, c, b.sec, b.s, losses_only));
    });
    double global = local;
    MPI_Allreduce(&local, &global, 1, MPI_DOUBLE, MPI_MAX, comm_);
    return global;
  }

  std::vector<KeyedForce>
  Simulation::gather_pair_forces() const
  {
    std::vector<KeyedForce> mine;
    std::visit(
      [&](const auto &store) {
        const auto &law = store.ball_law;
        for (const auto &p : store.pairs)
          {
            if (!(p.j < balls_.n_owned || balls_.id[p.i] < balls_.id[p.j]))
              continue; // a shared pair once
            const Vec2   d    = minimum_image(balls_.x[p.j] - balls_.x[p.i]);
            const double r    = balls_.radius[p.i] + balls_.radius[p.j];
            const double dist = d.norm();
            if (!(dist < r))
              continue;
            mine.push_back({make_key(balls_.id[p.i], balls_.id[p.j]),
                            contact_normal_force(law, p.s, r - dist),
                            contact_shear_force(law, p.s),
                            0});
          }
        for (const auto &p : store.wall_pairs)
          {
            Vec2         n;
            const double overlap = balls_.radius[p.i] - walls_[p.wall].distance(balls_.x[p.i], n);
            if (!(overlap > 0))
              continue;
            mine.push_back({PairKey{-1 - static_cast<BallId>(p.wall), balls_.id[p.i]},
                            contact_normal_force(store.wall_law, p.s, overlap),
                            contact_shear_force(store.wall_law, p.s),
                            0});
          }
      },
      stores_);
    int rank, size;
    MPI_Comm_rank(comm_, &rank);
    MPI_Comm_size(comm_, &size);
    const int        bytes = static_cast<int>(mine.size() * sizeof(KeyedForce));
    std::vector<int> counts(size), displs(size);
    MPI_Gather(&bytes, 1, MPI_INT, counts.data(), 1, MPI_INT, 0, comm_);
    std::vector<KeyedForce> all;
    if (rank == 0)
      {
        long total = 0;
        for (int p = 0; p < size; ++p)
          {
            displs[p] = static_cast<int>(total);
            total += counts[p];
          }
        all.resize(total / sizeof(KeyedForce));
      }
    MPI_Gatherv(
      mine.data(), bytes, MPI_BYTE, all.data(), counts.data(), displs.data(), MPI_BYTE, 0, comm_);
    for (const BondRecord &b : gather_bonds())
      all.push_back({PairKey{b.a, b.b}, b.fn, b.fs, 1});
    std::sort(all.begin(), all.end(), [](const KeyedForce &l, const KeyedForce &r) {
      return l.key < r.key || (l.key == r.key && l.bond < r.bond);
    });
    return all;
  }
} // namespace cairn::dem
