#include "simulation.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>

#include "error.h"

namespace cairn::dem
{
  namespace
  {
    std::string fmt(double v)
    {
      std::ostringstream s;
      s.precision(6);
      s << v;
      return s.str();
    }

    template <typename T>
    void append_bytes(std::vector<char> &buf, const T &value)
    {
      const std::size_t n = buf.size();
      buf.resize(n + sizeof(T));
      std::memcpy(buf.data() + n, &value, sizeof(T));
    }

    double sign(double v) { return (v > 0) - (v < 0); }
  } // namespace

  Simulation::Simulation(MPI_Comm comm, const Domain &domain, const SimulationParameters &prm,
                         const ContactModel &ball_law, const ContactModel &wall_law)
    : comm_(comm), domain_(domain), prm_(prm)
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

  Balls::Record Simulation::make_ball(BallId id, const Vec2 &x, double radius, double density)
  {
    Balls::Record r;
    r.id      = id;
    r.x       = x;
    r.radius  = radius;
    r.mass    = density * M_PI * radius * radius;
    r.inertia = 0.5 * r.mass * radius * radius;
    return r;
  }

  void Simulation::add_ball(const Balls::Record &ball)
  {
    pending_.push_back(ball);
  }

  std::size_t Simulation::add_wall(const Wall &wall)
  {
    if (!(wall.length() > 0))
      throw InputError("Walls: wall " + std::to_string(walls_.size()) + " has zero length");
    walls_.push_back(wall);
    return walls_.size() - 1;
  }

  long Simulation::total_balls() const
  {
    long n = balls_.n_owned, total = 0;
    MPI_Allreduce(&n, &total, 1, MPI_LONG, MPI_SUM, comm_);
    return total;
  }

  void Simulation::setup()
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
    skin_  = prm_.skin > 0 ? prm_.skin : 0.2 * r_sum / pending_.size();
    reach_ = 2 * max_radius_ + skin_;
    decomp_ = std::make_unique<Decomposition>(comm_, domain_, reach_);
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

    wall_force_.assign(walls_.size(), Vec2::Zero());
    wall_stiffness_.assign(walls_.size(), 0.0);
    wall_contacts_.assign(walls_.size(), 0);

    setup_done_   = true;
    need_rebuild_ = true;
    detect_contacts();
    if (prm_.time_step > 0 && prm_.time_step > dt_crit_)
      throw InputError("Time stepping/time step: " + fmt(prm_.time_step) +
                       " s is above the critical step " + fmt(dt_crit_) +
                       " s of this scene (min sqrt(m/k) over the balls)");
    diag_.step = 0;
  }

  void Simulation::detect_contacts()
  {
    if (!need_rebuild_)
      {
        double local = 0;
        for (std::size_t i = 0; i < balls_.n_owned; ++i)
          local = std::max(local, (balls_.x[i] - x_at_build_[i]).squaredNorm());
        double global = local;
        if (decomp_->n_ranks() > 1)
          MPI_Allreduce(&local, &global, 1, MPI_DOUBLE, MPI_MAX, comm_);
        need_rebuild_ = global > 0.25 * skin_ * skin_;
      }
    if (!need_rebuild_)
      return;
    std::visit([this](auto &store) { rebuild(store); }, stores_);
    need_rebuild_ = false;
  }

  template <typename Law>
  void Simulation::rebuild(ContactStore<Law> &store)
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

    // 2. Balls that leave this rank take the history of their contacts along.
    std::vector<std::int8_t> dir(balls_.n_owned, -1);
    bool any_leaving = false;
    for (std::size_t i = 0; i < balls_.n_owned; ++i)
      {
        dir[i]      = static_cast<std::int8_t>(decomp_->migration_direction(balls_.x[i]));
        any_leaving = any_leaving || dir[i] >= 0;
      }
    std::vector<char> payload[2];
    if (any_leaving)
      {
        auto direction_of = [&](std::uint32_t i) { return i < balls_.n_owned ? dir[i] : -1; };
        for (std::size_t k = 0; k < store.pairs.size(); ++k)
          {
            const int di = direction_of(store.pairs[k].i), dj = direction_of(store.pairs[k].j);
            if (di >= 0)
              append_bytes(payload[di], old[k]);
            if (dj >= 0 && dj != di)
              append_bytes(payload[dj], old[k]);
          }
        for (std::size_t k = 0; k < store.wall_pairs.size(); ++k)
          if (const int di = direction_of(store.wall_pairs[k].i); di >= 0)
            append_bytes(payload[di], old[n_ball_states + k]);
      }

    // 3. Migration and periodic wrap.
    balls_.clear_ghosts();
    decomp_->wrap(balls_);
    std::vector<char> received;
    decomp_->migrate(balls_, dir, payload, received);
    for (std::size_t pos = 0; pos + sizeof(KeyedState) <= received.size();
         pos += sizeof(KeyedState))
      {
        KeyedState ks;
        std::memcpy(&ks, received.data() + pos, sizeof ks);
        old.push_back(ks);
      }
    std::sort(old.begin(), old.end(),
              [](const KeyedState &l, const KeyedState &r) { return l.key < r.key; });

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
    for (const auto &c : cand)
      {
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
          const double reach = balls_.radius[i] + skin_;
          if ((balls_.x[i] - walls_[w].closest_point(balls_.x[i])).squaredNorm() < reach * reach)
            {
              typename Law::State s{};
              if (auto f = wall_states.find({-1 - static_cast<BallId>(w), balls_.id[i]});
                  f != wall_states.end())
                s = f->second;
              store.wall_pairs.push_back({w, i, s});
            }
        }

    x_at_build_.assign(balls_.x.begin(), balls_.x.begin() + balls_.n_owned);
    ++rebuilds_;
    estimate_time_step(store);
  }

  template <typename Law>
  void Simulation::estimate_time_step(ContactStore<Law> &store)
  {
    // PFC's estimate (REFERENCE.md 3): per ball sqrt(m / sum k) and sqrt(I / sum k_rot), summed
    // over the ball's potential contacts (pairs within the skin), at least one contact.
    const std::size_t n = balls_.n_owned;
    std::vector<double> kt(n, 0.0), kr(n, 0.0);
    const double kb = store.ball_law.normal_stiffness() + store.ball_law.shear_stiffness();
    const double ksb = store.ball_law.shear_stiffness();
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
        if (prm_.time_step > dt_crit_ && step_ > 0)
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

  void Simulation::compute_forces(const bool diagnose)
  {
    std::fill(balls_.f.begin(), balls_.f.end(), Vec2::Zero());
    std::fill(balls_.moment.begin(), balls_.moment.end(), 0.0);
    std::fill(wall_force_.begin(), wall_force_.end(), Vec2::Zero());
    std::fill(wall_stiffness_.begin(), wall_stiffness_.end(), 0.0);
    std::fill(wall_contacts_.begin(), wall_contacts_.end(), 0);
    sums_ = ForceSums();
    const ForceContext ctx{dt_,
                           {domain_.periodic[0], domain_.periodic[1]},
                           {domain_.length(0), domain_.length(1)},
                           prm_.viscous_normal,
                           prm_.viscous_shear};
    std::visit(
      [&](auto &store) {
        using Law = std::decay_t<decltype(store.ball_law)>;
        if (diagnose)
          {
            compute_pair_forces<Law, true>(store, balls_, ctx, sums_);
            compute_wall_forces<Law, true>(store, balls_, walls_, wall_force_, wall_stiffness_,
                                           wall_contacts_, ctx, sums_);
          }
        else
          {
            compute_pair_forces<Law, false>(store, balls_, ctx, sums_);
            compute_wall_forces<Law, false>(store, balls_, walls_, wall_force_, wall_stiffness_,
                                            wall_contacts_, ctx, sums_);
          }
      },
      stores_);

    // Wall reactions are sums over all ranks; needed every step by servo walls.
    const bool any_servo =
      std::any_of(walls_.begin(), walls_.end(), [](const Wall &w) { return w.servo; });
    if (!walls_.empty() && (diagnose || any_servo))
      {
        const std::size_t  nw = walls_.size();
        std::vector<double> buf(3 * nw), sum(3 * nw);
        for (std::size_t w = 0; w < nw; ++w)
          {
            buf[3 * w]     = wall_force_[w].x();
            buf[3 * w + 1] = wall_force_[w].y();
            buf[3 * w + 2] = wall_stiffness_[w];
          }
        MPI_Allreduce(buf.data(), sum.data(), 3 * nw, MPI_DOUBLE, MPI_SUM, comm_);
        std::vector<long> nc(nw);
        MPI_Allreduce(wall_contacts_.data(), nc.data(), nw, MPI_LONG, MPI_SUM, comm_);
        for (std::size_t w = 0; w < nw; ++w)
          {
            walls_[w].force             = Vec2(sum[3 * w], sum[3 * w + 1]);
            walls_[w].contact_stiffness = sum[3 * w + 2];
            walls_[w].contacts          = nc[w];
          }
      }
  }

  void Simulation::integrate(const bool diagnose)
  {
    const double alpha = prm_.local_damping;
    const double dt    = dt_;
    const Vec2   g     = prm_.gravity;
    const bool   energy = prm_.track_energy;
    double unbalanced = 0, kinetic = 0, damping = 0, vmax2 = 0;
    long   free_balls = 0;
    for (std::size_t i = 0; i < balls_.n_owned; ++i)
      {
        const double m   = balls_.mass[i];
        const Vec2   F   = balls_.f[i] + balls_.f_ext[i] + m * g;
        const Vec2   v0  = balls_.v[i];
        const double w0  = balls_.omega[i];
        const std::uint8_t fix = balls_.fixity[i];
        Vec2 &v = balls_.v[i];
        Vec2 Fd = Vec2::Zero();
        // Central differences with PFC local damping F_d = -alpha |F| sign(v) per dof.
        for (int d = 0; d < 2; ++d)
          if (!(fix & (d == 0 ? dof_x : dof_y)))
            {
              Fd[d] = -alpha * std::abs(F[d]) * sign(v[d]);
              v[d] += (F[d] + Fd[d]) / m * dt;
            }
        double Md = 0;
        const double M = balls_.moment[i];
        if (!(fix & dof_rotation))
          {
            Md = -alpha * std::abs(M) * sign(balls_.omega[i]);
            balls_.omega[i] += (M + Md) / balls_.inertia[i] * dt;
          }
        balls_.x[i] += v * dt;
        balls_.theta[i] += balls_.omega[i] * dt;
        if (energy || diagnose)
          {
            const Vec2   vm = 0.5 * (v0 + v);
            const double wm = 0.5 * (w0 + balls_.omega[i]);
            damping += (Fd.dot(vm) + Md * wm) * dt;
            if (diagnose)
              {
                kinetic += 0.5 * m * vm.squaredNorm() + 0.5 * balls_.inertia[i] * wm * wm;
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
    update_walls();
    decomp_->update_ghosts(balls_);
    ++step_;
    time_ += dt;

    if (diagnose)
      {
        double loc[5] = {unbalanced, kinetic, sums_.strain_energy, sums_.contact_force,
                         static_cast<double>(free_balls)};
        double glob[5];
        MPI_Allreduce(loc, glob, 5, MPI_DOUBLE, MPI_SUM, comm_);
        long lc[2] = {sums_.contacts, static_cast<long>(balls_.n_owned)}, gc[2];
        MPI_Allreduce(lc, gc, 2, MPI_LONG, MPI_SUM, comm_);
        double vmax = 0;
        MPI_Allreduce(&vmax2, &vmax, 1, MPI_DOUBLE, MPI_MAX, comm_);
        diag_.step               = step_;
        diag_.time               = time_;
        diag_.balls              = gc[1];
        diag_.contacts           = gc[0];
        diag_.mean_unbalanced    = glob[4] > 0 ? glob[0] / glob[4] : 0;
        diag_.mean_contact_force = gc[0] > 0 ? glob[3] / gc[0] : 0;
        diag_.unbalanced_ratio =
          diag_.mean_contact_force > 0 ? diag_.mean_unbalanced / diag_.mean_contact_force
                                       : (diag_.mean_unbalanced > 0 ? 1.0 : 0.0);
        diag_.kinetic_energy = glob[1];
        diag_.strain_energy  = glob[2];
        diag_.damping_work   = damping_work_;
        diag_.max_speed      = std::sqrt(vmax);
      }
  }

  void Simulation::update_walls()
  {
    for (auto &w : walls_)
      {
        if (w.servo)
          {
            // REFERENCE.md 3.2: v = G (F_target - F_measured) along the inward normal.
            double speed;
            if (w.contact_stiffness > 0)
              speed = w.servo_alpha / (w.contact_stiffness * dt_) *
                      (w.target_force - w.normal_force());
            else
              speed = w.max_speed;
            speed      = std::clamp(speed, -w.max_speed, w.max_speed);
            w.velocity = speed * w.inward_normal();
          }
        w.p0 += w.velocity * dt_;
        w.p1 += w.velocity * dt_;
      }
  }

  void Simulation::cycle(const std::uint64_t n)
  {
    for (std::uint64_t k = 0; k < n; ++k)
      {
        const bool diagnose = k + 1 == n;
        detect_contacts();
        compute_forces(diagnose);
        integrate(diagnose);
      }
  }

  std::vector<Balls::Record> Simulation::gather_balls() const
  {
    std::vector<Balls::Record> mine;
    mine.reserve(balls_.n_owned);
    for (std::size_t i = 0; i < balls_.n_owned; ++i)
      mine.push_back(balls_.record(i));
    int rank, size;
    MPI_Comm_rank(comm_, &rank);
    MPI_Comm_size(comm_, &size);
    const int bytes = static_cast<int>(mine.size() * sizeof(Balls::Record));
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
    MPI_Gatherv(mine.data(), bytes, MPI_BYTE, all.data(), counts.data(), displs.data(),
                MPI_BYTE, 0, comm_);
    std::sort(all.begin(), all.end(),
              [](const Balls::Record &a, const Balls::Record &b) { return a.id < b.id; });
    return all;
  }

  Vec2 Simulation::contact_force(const BallId id) const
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

  void Simulation::set_external_force(const BallId id, const Vec2 &f)
  {
    for (auto &b : pending_)
      if (b.id == id)
        b.f_ext = f;
    for (std::size_t i = 0; i < balls_.n_owned; ++i)
      if (balls_.id[i] == id)
        balls_.f_ext[i] = f;
  }

  void Simulation::prescribe_velocity(const BallId id, const std::uint8_t dofs, const Vec2 &v,
                                      const double omega)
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
} // namespace cairn::dem
