// Checkpoint and resume of the DEM engine: Simulation::write_checkpoint and
// Simulation::read_checkpoint. Kept apart from simulation.cc so that the engine's step stays
// readable; what is stored and why is documented in simulation.h.
//
// Format (all integers native-endian, written by rank 0):
//   "CAIRNDEM"  u32 version  u32 ranks  u64 step  u32 sizeof(Balls::Record)
//   u32 contact-law index  u32 sizeof(law State)  u32 walls
//   per rank: u64 length, then that rank's bytes (see pack below)
#include <algorithm>
#include <cstring>
#include <istream>
#include <ostream>
#include <unordered_map>

#include "error.h"
#include "serialize.h"
#include "simulation.h"

namespace cairn::dem
{
  namespace
  {
    constexpr char magic[8] = {'C', 'A', 'I', 'R', 'N', 'D', 'E', 'M'};
    // Layout 8: the bond model's index and law (a parallel bond's and a flat joint's with
    // their corrosion parameters; a flat joint's gapped fraction, gap ratio and viscosity) and
    // its bonds' states (a parallel bond's corroded radius; a flat joint's initial gap g_0, its
    // elements' corroded fractions, the ends their corrosion fronts started from, their creep
    // closings and Kelvin units); a generalized Kelvin contact's state with its normal chain's
    // offset
    constexpr std::uint32_t version = 8;

    struct Header
    {
      char          magic[8];
      std::uint32_t version, ranks;
      std::uint64_t step;
      std::uint32_t record_size, law, state_size, walls;
    };

    /// A ball-wall state in a checkpoint: the wall, the ball's id, the law's state.
    template <typename State>
    struct SavedWallPair
    {
      std::uint32_t wall;
      BallId        id;
      State         s;
    };
  } // namespace

  void
  Simulation::write_checkpoint(std::ostream &out) const
  {
    if (!setup_done_)
      throw std::logic_error("write_checkpoint before setup()");
    ByteWriter w;
    // Global scalars (the same on every rank; stored per rank for simplicity).
    w.put(step_);
    w.put(time_);
    w.put(dt_);
    w.put(dt_crit_);
    w.put(skin_);
    w.put(reach_);
    w.put(max_radius_);
    w.put(rebuilds_);
    w.put(static_cast<std::uint8_t>(need_rebuild_));
    w.put(damping_work_);
    w.put(diag_);
    w.put(domain_);
    w.put(decomp_->cuts());
    w.put(walls_);
    // The bond model (its index in BondModel) and its law; its bonds' states at the end.
    w.put(static_cast<std::uint32_t>(bond_stores_.index()));
    std::visit([&](const auto &bs) { w.put(bs.law); }, bond_stores_);
    w.put(static_cast<std::uint8_t>(contact_released_));
    w.put(std::vector<long>(cracks_local_, cracks_local_ + 3));
    w.put(cracks_);
    // Owned balls in local order, with the forces of the last step (scenes read them between
    // cycles) and the positions at the last Verlet build.
    std::vector<Balls::Record> records;
    records.reserve(balls_.n_owned);
    for (std::size_t i = 0; i < balls_.n_owned; ++i)
      records.push_back(balls_.record(i));
    w.put(records);
    w.put(std::vector<Vec2>(balls_.f.begin(), balls_.f.begin() + balls_.n_owned));
    w.put(std::vector<double>(balls_.moment.begin(), balls_.moment.begin() + balls_.n_owned));
    w.put(x_at_build_);
    std::uint32_t law_index = static_cast<std::uint32_t>(stores_.index()), state_size = 0;
    std::visit(
      [&](const auto &store) {
        using State = typename std::decay_t<decltype(store)>::State;
        state_size  = sizeof(State);
        w.put(store.ball_law.mu);
        w.put(store.wall_law.mu);
        w.put(store.keys);
        std::vector<State> states;
        states.reserve(store.pairs.size());
        for (const auto &p : store.pairs)
          states.push_back(p.s);
        w.put(states);
        std::vector<SavedWallPair<State>> walls;
        walls.reserve(store.wall_pairs.size());
        for (const auto &p : store.wall_pairs)
          walls.push_back({p.wall, balls_.id[p.i], p.s});
        w.put(walls);
      },
      stores_);
    std::visit(
      [&](const auto &bs) {
        using State = typename std::decay_t<decltype(bs)>::State;
        w.put(bs.keys);
        std::vector<State> bond_states;
        bond_states.reserve(bs.bonds.size());
        for (const auto &b : bs.bonds)
          bond_states.push_back(b.s);
        w.put(bond_states);
      },
      bond_stores_);

    // Gather the ranks' blocks on rank 0.
    int rank, size;
    MPI_Comm_rank(comm_, &rank);
    MPI_Comm_size(comm_, &size);
    const long long        mine = static_cast<long long>(w.bytes().size());
    std::vector<long long> lengths(size);
    MPI_Gather(&mine, 1, MPI_LONG_LONG, lengths.data(), 1, MPI_LONG_LONG, 0, comm_);
    std::vector<int>  counts(size), displs(size);
    std::vector<char> all;
    if (rank == 0)
      {
        long long total = 0;
        for (int p = 0; p < size; ++p)
          {
            counts[p] = static_cast<int>(lengths[p]);
            displs[p] = static_cast<int>(total);
            total += lengths[p];
          }
        all.resize(total);
      }
    MPI_Gatherv(w.bytes().data(),
                static_cast<int>(mine),
                MPI_BYTE,
                all.data(),
                counts.data(),
                displs.data(),
                MPI_BYTE,
                0,
                comm_);
    if (rank != 0)
      return;
    Header h{};
    std::memcpy(h.magic, magic, 8);
    h.version     = version;
    h.ranks       = static_cast<std::uint32_t>(size);
    h.step        = step_;
    h.record_size = sizeof(Balls::Record);
    h.law         = law_index;
    h.state_size  = state_size;
    h.walls       = static_cast<std::uint32_t>(walls_.size());
    out.write(reinterpret_cast<const char *>(&h), sizeof h);
    for (int p = 0; p < size; ++p)
      {
        const std::uint64_t n = static_cast<std::uint64_t>(lengths[p]);
        out.write(reinterpret_cast<const char *>(&n), sizeof n);
        out.write(all.data() + displs[p], static_cast<std::streamsize>(n));
      }
  }

  void
  Simulation::read_checkpoint(std::istream &in)
  {
    if (setup_done_)
      throw std::logic_error("read_checkpoint after setup()");
    int rank, size;
    MPI_Comm_rank(comm_, &rank);
    MPI_Comm_size(comm_, &size);
    // Rank 0 reads and checks the header and the blocks, then tells every rank.
    std::string       error;
    std::vector<char> all;
    std::vector<int>  counts(size), displs(size);
    if (rank == 0)
      {
        Header h{};
        in.read(reinterpret_cast<char *>(&h), sizeof h);
        const std::uint32_t law_index  = static_cast<std::uint32_t>(stores_.index());
        const std::uint32_t state_size = std::visit(
          [](const auto &store) {
            return static_cast<std::uint32_t>(
              sizeof(typename std::decay_t<decltype(store)>::State));
          },
          stores_);
        if (!in || std::memcmp(h.magic, magic, 8) != 0)
          error = "checkpoint: not a cairn DEM checkpoint";
        else if (h.version != version)
          error = "checkpoint: format version " + std::to_string(h.version) +
                  ", this build reads version " + std::to_string(version);
        else if (h.ranks != static_cast<std::uint32_t>(size))
          error = "checkpoint: written on " + std::to_string(h.ranks) + " rank" +
                  (h.ranks > 1 ? "s" : "") + ", this run has " + std::to_string(size) +
                  " (resume on the same number of ranks)";
        else if (h.record_size != sizeof(Balls::Record) || h.law != law_index ||
                 h.state_size != state_size)
          error = "checkpoint: written by a build with another ball record or contact law "
                  "(Contact/model must be the same as in the checkpointed run)";
        else if (h.walls != walls_.size())
          error = "checkpoint: " + std::to_string(h.walls) + " walls, the scene has " +
                  std::to_string(walls_.size());
        else
          {
            long long total = 0;
            for (int p = 0; p < size && error.empty(); ++p)
              {
                std::uint64_t n = 0;
                in.read(reinterpret_cast<char *>(&n), sizeof n);
                if (!in || n > (1ULL << 31))
                  {
                    error = "checkpoint: truncated or corrupt";
                    break;
                  }
                counts[p] = static_cast<int>(n);
                displs[p] = static_cast<int>(total);
                all.resize(total + n);
                in.read(all.data() + total, static_cast<std::streamsize>(n));
                if (!in)
                  error = "checkpoint: truncated or corrupt";
                total += n;
              }
          }
      }
    {
      int n = static_cast<int>(error.size());
      MPI_Bcast(&n, 1, MPI_INT, 0, comm_);
      error.resize(n);
      MPI_Bcast(error.data(), n, MPI_CHAR, 0, comm_);
      if (!error.empty())
        throw InputError(error);
    }
    int mine = 0;
    MPI_Scatter(counts.data(), 1, MPI_INT, &mine, 1, MPI_INT, 0, comm_);
    std::vector<char> block(mine);
    MPI_Scatterv(
      all.data(), counts.data(), displs.data(), MPI_BYTE, block.data(), mine, MPI_BYTE, 0, comm_);
    all.clear();

    ByteReader          r(block);
    std::uint8_t        need_rebuild = 0;
    std::vector<double> cuts;
    std::vector<long>   cracks_local;
    std::vector<Wall>   walls;
    r.get(step_);
    r.get(time_);
    r.get(dt_);
    r.get(dt_crit_);
    r.get(skin_);
    r.get(reach_);
    r.get(max_radius_);
    r.get(rebuilds_);
    r.get(need_rebuild);
    r.get(damping_work_);
    r.get(diag_);
    r.get(domain_);
    r.get(cuts);
    r.get(walls);
    const auto bond_model = r.get<std::uint32_t>();
    if (!emplace_alternative(bond_stores_, bond_model))
      throw std::runtime_error("checkpoint: corrupt data (bond model " +
                               std::to_string(bond_model) + ")");
    std::visit([&](auto &bs) { r.get(bs.law); }, bond_stores_);
    const bool pairs_held = std::visit([](const auto &bs) { return bs.holds_pair; }, bond_stores_);
    std::uint8_t contact_released = 0;
    r.get(contact_released);
    contact_released_ = contact_released != 0; // rank-local; rebuild_due() reduces it
    r.get(cracks_local);
    r.get(cracks_);
    if (cracks_local.size() != 3 || walls.size() != walls_.size())
      throw std::runtime_error("checkpoint: corrupt data");
    walls_ = walls;
    std::copy(cracks_local.begin(), cracks_local.end(), cracks_local_);
    std::vector<Balls::Record> records;
    std::vector<Vec2>          f;
    std::vector<double>        moment;
    r.get(records);
    r.get(f);
    r.get(moment);
    r.get(x_at_build_);
    if (f.size() != records.size() || moment.size() != records.size() ||
        x_at_build_.size() != records.size())
      throw std::runtime_error("checkpoint: corrupt data");

    decomp_ = std::make_unique<Decomposition>(comm_, domain_, reach_);
    decomp_->restore_cuts(cuts);
    pending_.clear();
    pending_.shrink_to_fit();
    balls_ = Balls();
    for (const auto &b : records)
      balls_.push_back(b);
    balls_.n_owned = balls_.size();
    std::unordered_map<BallId, std::uint32_t> owned_slot;
    for (std::uint32_t i = 0; i < balls_.n_owned; ++i)
      {
        balls_.f[i]      = f[i];
        balls_.moment[i] = moment[i];
        owned_slot.emplace(balls_.id[i], i);
      }

    // The ghosts and the candidate pairs exactly as the last build made them: with every rank's
    // owned balls back at their build positions (in the same local order), build_ghosts and
    // find_pairs repeat the build. Then the current positions, and the ghosts refreshed as
    // after any step.
    std::vector<Vec2> now(balls_.x.begin(), balls_.x.end());
    std::copy(x_at_build_.begin(), x_at_build_.end(), balls_.x.begin());
    decomp_->build_ghosts(balls_);
    std::vector<CandidatePair> cand;
    find_pairs(balls_, skin_, reach_, cand);
    std::copy(now.begin(), now.end(), balls_.x.begin());
    decomp_->update_ghosts(balls_);

    int bad = 0;
    std::visit(
      [&](auto &store) {
        using State = typename std::decay_t<decltype(store)>::State;
        double ball_mu, wall_mu;
        r.get(ball_mu);
        r.get(wall_mu);
        store.ball_law.mu = ball_mu;
        store.wall_law.mu = wall_mu;
        std::vector<PairKey>              keys;
        std::vector<State>                states;
        std::vector<SavedWallPair<State>> walls_saved;
        r.get(keys);
        r.get(states);
        r.get(walls_saved);
        bad = states.size() != keys.size();
        store.pairs.clear();
        store.keys.clear();
        if (!pairs_held)
          {
            bad = bad || keys.size() != cand.size();
            for (std::size_t k = 0; k < cand.size() && !bad; ++k)
              {
                if (!(cand[k].key == keys[k]))
                  bad = 1;
                store.pairs.push_back({cand[k].i, cand[k].j, states[k]});
                store.keys.push_back(keys[k]);
              }
          }
        else
          // With bonds that hold their pairs the list is the candidates less the bonded
          // pairs, plus the pairs released since the build at its end: each saved pair found
          // among the candidates, in the saved order.
          for (std::size_t k = 0; k < keys.size() && !bad; ++k)
            {
              const auto c = std::lower_bound(cand.begin(),
                                              cand.end(),
                                              keys[k],
                                              [](const CandidatePair &l, const PairKey &key) {
                                                return l.key < key;
                                              });
              if (c == cand.end() || !(c->key == keys[k]))
                bad = 1;
              else
                {
                  store.pairs.push_back({c->i, c->j, states[k]});
                  store.keys.push_back(keys[k]);
                }
            }
        store.wall_pairs.clear();
        for (const auto &wp : walls_saved)
          {
            const auto it = owned_slot.find(wp.id);
            if (it == owned_slot.end() || wp.wall >= walls_.size())
              {
                bad = 1;
                break;
              }
            store.wall_pairs.push_back({wp.wall, it->second, wp.s});
          }
        using Law = std::decay_t<decltype(store.ball_law)>;
        if constexpr (has_time_step<Law>::value)
          {
            store.ball_law.set_time_step(dt_);
            store.wall_law.set_time_step(dt_);
          }
      },
      stores_);
    std::visit(
      [&](auto &bs) {
        using Store = std::decay_t<decltype(bs)>;
        std::vector<PairKey>               bond_keys;
        std::vector<typename Store::State> bond_states;
        r.get(bond_keys);
        r.get(bond_states);
        bad         = bad || bond_keys.size() != bond_states.size() || !r.at_end();
        int any_bad = bad;
        MPI_Allreduce(&bad, &any_bad, 1, MPI_INT, MPI_MAX, comm_);
        if (any_bad)
          throw std::runtime_error("checkpoint: the contact list of the checkpoint could not be "
                                   "rebuilt (corrupt file, or another build of cairn)");
        bs.pending.clear();
        bs.pending.reserve(bond_keys.size());
        for (std::size_t k = 0; k < bond_keys.size(); ++k)
          bs.pending.emplace_back(bond_keys[k], bond_states[k]);
      },
      bond_stores_);
    link_pending_bonds();

    wall_sums_.reset(walls_.size());
    sums_ = ForceSums();
    guard_failure_.clear();
    need_rebuild_ = need_rebuild != 0;
    setup_done_   = true;
  }
} // namespace cairn::dem
