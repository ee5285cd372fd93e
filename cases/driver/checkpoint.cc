#include "checkpoint.h"

#include <cairn/revision.h>
#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <csignal>
#include <cstring>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>

#include "dem/error.h"

namespace cairn
{
  ParameterBlock
  checkpoint_block(CheckpointSettings &s)
  {
    ParameterBlock b("Checkpoint");
    b.add("interval steps",
          s.interval_steps,
          "0",
          dealii::Patterns::Integer(0),
          "Write DIR/checkpoint/checkpoint.bin at the first safe point of "
          "the scene at least this many steps after the last one; 0 = "
          "not by steps. Resume with --resume DIR.");
    b.add("interval minutes",
          s.interval_minutes,
          "0",
          dealii::Patterns::Double(0),
          "... or this many minutes of wall time after it; 0 = not by "
          "time. SIGTERM and SIGINT always write a final checkpoint.");
    return b;
  }

  namespace
  {
    constexpr char file_magic[8] = {'C', 'A', 'I', 'R', 'N', 'C', 'K', 'P'};
    // Version 3: after the parameters the writer's git revision and the scene's phase.
    // Version 2 (no phase) and 1 (no revision either) are still read: checkpoints of the
    // scene's main loop.
    constexpr std::uint32_t file_version = 3;

    volatile std::sig_atomic_t stop_signal = 0;
    extern "C" void
    on_stop_signal(int sig)
    {
      stop_signal = sig;
    }

    /// Writes all bytes to a new file and fsyncs it; "" on success, else the reason.
    std::string
    write_synced(const std::filesystem::path &path, const std::vector<char> &bytes)
    {
      const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      if (fd < 0)
        return std::strerror(errno);
      std::size_t done = 0;
      while (done < bytes.size())
        {
          const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
          if (n < 0 && errno == EINTR)
            continue;
          if (n <= 0)
            {
              const std::string why = n < 0 ? std::strerror(errno) : "short write";
              ::close(fd);
              return why;
            }
          done += static_cast<std::size_t>(n);
        }
      if (::fsync(fd) != 0)
        {
          const std::string why = std::strerror(errno);
          ::close(fd);
          return why;
        }
      if (::close(fd) != 0)
        return std::strerror(errno);
      return "";
    }

    void
    sync_directory(const std::filesystem::path &dir)
    {
      const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY);
      if (fd >= 0)
        {
          ::fsync(fd);
          ::close(fd);
        }
    }

    struct FileContents
    {
      std::uint32_t     ranks = 0;
      std::uint64_t     step  = 0;
      std::string       scene, parameters;
      std::string       revision = "unknown (format 1)";
      std::string       phase;
      std::vector<char> scene_bytes, sim_bytes;
    };

    /// Reads and checks one checkpoint file; "" on success, else what is wrong with it.
    std::string
    read_file(const std::filesystem::path &path, FileContents &c)
    {
      std::ifstream in(path, std::ios::binary);
      if (!in)
        return "cannot be opened";
      std::vector<char> b((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
      if (b.size() < 8 + 4 + 4 + 8 + 8 || std::memcmp(b.data(), file_magic, 8) != 0)
        return "is not a cairn checkpoint";
      std::uint64_t sum;
      std::memcpy(&sum, b.data() + b.size() - 8, 8);
      if (dem::fnv1a(b.data(), b.size() - 8) != sum)
        return "is truncated or corrupt (checksum)";
      try
        {
          dem::ByteReader r(b.data() + 8, b.size() - 16);
          const auto      v = r.get<std::uint32_t>();
          if (v != file_version && v != 1)
            return "has format version " + std::to_string(v) + ", this build reads 1 to " +
                   std::to_string(file_version);
          r.get(c.ranks);
          r.get(c.step);
          r.get(c.scene);
          r.get(c.parameters);
          if (v >= 2)
            r.get(c.revision);
          if (v >= 3)
            r.get(c.phase);
          c.scene_bytes = r.get_bytes();
          c.sim_bytes   = r.get_bytes();
        }
      catch (const std::exception &e)
        {
          return e.what();
        }
      return "";
    }

    void
    broadcast(std::vector<char> &b, MPI_Comm comm)
    {
      long long n = static_cast<long long>(b.size());
      MPI_Bcast(&n, 1, MPI_LONG_LONG, 0, comm);
      b.resize(n);
      MPI_Bcast(b.data(), static_cast<int>(n), MPI_BYTE, 0, comm);
    }
    void
    broadcast(std::string &s, MPI_Comm comm)
    {
      std::vector<char> b(s.begin(), s.end());
      broadcast(b, comm);
      s.assign(b.begin(), b.end());
    }
  } // namespace

  std::string
  resume_parameters(const std::string                  &short_prm,
                    const std::vector<std::string>     &reading,
                    std::map<std::string, std::string> *reading_values)
  {
    std::istringstream       in(short_prm);
    std::string              line, out;
    std::vector<std::string> path; // the open subsections
    int                      skip_depth = 0;
    while (std::getline(in, line))
      {
        const auto        first = line.find_first_not_of(" \t");
        const std::string t     = first == std::string::npos ? "" : line.substr(first);
        bool              skip  = skip_depth > 0;
        if (t.rfind("subsection ", 0) == 0)
          {
            path.push_back(t.substr(11));
            if (skip_depth == 0 && t == "subsection Checkpoint")
              skip = true, skip_depth = static_cast<int>(path.size());
          }
        else if (t == "end")
          {
            if (skip_depth == static_cast<int>(path.size()))
              skip_depth = 0;
            if (!path.empty())
              path.pop_back();
          }
        else if (!skip && t.rfind("set ", 0) == 0)
          {
            const auto  eq   = t.find('=');
            std::string name = t.substr(4, eq == std::string::npos ? std::string::npos : eq - 4);
            name.erase(name.find_last_not_of(" \t") + 1);
            std::string full;
            for (const auto &p : path)
              full += p + "/";
            full += name;
            if (std::find(reading.begin(), reading.end(), full) != reading.end())
              {
                if (reading_values)
                  {
                    std::string v = eq == std::string::npos ? "" : t.substr(eq + 1);
                    v.erase(0, v.find_first_not_of(" \t"));
                    (*reading_values)[full] = v;
                  }
                skip = true;
              }
          }
        if (!skip && !t.empty())
          out += line + "\n";
      }
    return out;
  }

  void
  Checkpointer::begin_phase(const std::string &phase)
  {
    if (phase == phase_)
      return;
    phase_     = phase;
    last_step_ = 0;
  }

  dem::GenesisCheckpoints
  genesis_checkpoints(Checkpointer *checkpoint)
  {
    dem::GenesisCheckpoints g;
    if (!checkpoint)
      return g;
    checkpoint->begin_phase("genesis");
    g.safe_point = [checkpoint](const dem::Simulation                      &sim,
                                const dem::GenesisCheckpoints::StateWriter &state) {
      checkpoint->safe_point(sim, state);
    };
    if (checkpoint->resuming() && checkpoint->resumed_phase() == "genesis")
      {
        g.saved   = checkpoint->scene_bytes();
        g.restore = [checkpoint](dem::Simulation &sim) { checkpoint->restore(sim); };
      }
    return g;
  }

  void
  Checkpointer::install_signal_handlers()
  {
    std::signal(SIGTERM, on_stop_signal);
    std::signal(SIGINT, on_stop_signal);
  }

  Checkpointer::Checkpointer(MPI_Comm                        comm,
                             const std::filesystem::path    &output_dir,
                             const CheckpointSettings       &settings,
                             const std::string              &scene,
                             const std::string              &parameters,
                             const std::filesystem::path    &resume_from,
                             const std::vector<std::string> &reading)
    : comm_(comm)
    , dir_(output_dir / "checkpoint")
    , settings_(settings)
    , scene_(scene)
    , parameters_(parameters)
    , last_time_(std::chrono::steady_clock::now())
  {
    MPI_Comm_rank(comm_, &rank_);
    install_signal_handlers();
    if (resume_from.empty())
      return;
    resuming_ = true;
    int ranks;
    MPI_Comm_size(comm_, &ranks);
    std::string  error;
    FileContents c;
    if (rank_ == 0)
      {
        const auto      dir    = resume_from / "checkpoint";
        const auto      latest = dir / "checkpoint.bin", previous = dir / "checkpoint.1.bin";
        std::string     why = read_file(latest, c);
        std::error_code ec;
        if (!std::filesystem::exists(latest, ec) && !std::filesystem::exists(previous, ec))
          error = "--resume " + resume_from.string() + ": no checkpoint there (" +
                  (std::filesystem::is_directory(dir, ec) ? dir.string() + " holds none" :
                                                            "no folder " + dir.string()) +
                  "): the run stopped before its first checkpoint; start it again without "
                  "--resume";
        else if (!why.empty())
          {
            const std::string why_previous = read_file(previous, c);
            if (why_previous.empty())
              std::cerr << "cairn: warning: " << latest.string() << " " << why << "; resuming from "
                        << previous.string() << std::endl;
            else
              error = "--resume " + resume_from.string() + ": " + latest.string() + " " + why;
          }
        if (error.empty() && c.scene != scene_)
          error = "--resume " + resume_from.string() + ": the checkpoint is of scene " + c.scene +
                  ", the case file is for scene " + scene_;
        if (error.empty() && c.ranks != static_cast<std::uint32_t>(ranks))
          error = "--resume " + resume_from.string() + ": the checkpoint was written on " +
                  std::to_string(c.ranks) + " rank" + (c.ranks > 1 ? "s" : "") + ", this run has " +
                  std::to_string(ranks) + " (resume on the same number of ranks)";
        if (error.empty() && c.revision != CAIRN_GIT_REVISION)
          // The parameter check compares the entries as written: a default or a derived value
          // that changed between the two builds passes it unseen, hence the line.
          std::cerr << "cairn: warning: the checkpoint was written by cairn " << c.revision
                    << ", this is " << CAIRN_GIT_REVISION
                    << ": defaults that changed between the two are not checked" << std::endl;
        if (error.empty())
          {
            std::map<std::string, std::string> then, now;
            const std::string                  a = resume_parameters(c.parameters, reading, &then),
                              b                  = resume_parameters(parameters_, reading, &now);
            if (a == b)
              for (const auto &[name, value] : now)
                if (then.count(name) && then[name] != value)
                  std::cout << "cairn: resuming with " << name << " = " << value
                            << " (the run used " << then[name]
                            << "): it changes only how the results are read" << std::endl;
            if (a != b)
              {
                std::istringstream sa(a), sb(b);
                std::string        la, lb;
                while (std::getline(sa, la) && std::getline(sb, lb) && la == lb)
                  {}
                auto trim = [](std::string s) {
                  s.erase(0, s.find_first_not_of(" \t"));
                  return s;
                };
                error = "--resume " + resume_from.string() +
                        ": the parameters differ from the checkpointed run's (\"" + trim(la) +
                        "\" there, \"" + trim(lb) +
                        "\" here); resume with the same case file and --set options";
              }
          }
      }
    broadcast(error, comm_);
    if (!error.empty())
      throw InputError(error);
    MPI_Bcast(&c.step, 1, MPI_UINT64_T, 0, comm_);
    broadcast(c.scene_bytes, comm_);
    broadcast(c.phase, comm_);
    resumed_step_  = c.step;
    resumed_phase_ = phase_ = c.phase;
    last_step_              = c.step;
    scene_bytes_            = std::move(c.scene_bytes);
    sim_bytes_              = std::move(c.sim_bytes); // rank 0 only
  }

  void
  Checkpointer::restore(dem::Simulation &sim)
  {
    std::istringstream in(std::string(sim_bytes_.begin(), sim_bytes_.end()));
    sim.read_checkpoint(in);
    sim_bytes_.clear();
    sim_bytes_.shrink_to_fit();
  }

  bool
  Checkpointer::due(const dem::Simulation &sim)
  {
    int flags[2] = {stop_signal != 0, 0}, any[2];
    if (rank_ == 0)
      {
        const double minutes =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - last_time_).count() / 60;
        flags[1] =
          (settings_.interval_steps > 0 && sim.step() - last_step_ >= settings_.interval_steps) ||
          (settings_.interval_minutes > 0 && minutes >= settings_.interval_minutes);
      }
    MPI_Allreduce(flags, any, 2, MPI_INT, MPI_MAX, comm_);
    stop_requested_ = any[0] != 0;
    return any[0] || any[1];
  }

  void
  Checkpointer::safe_point(const dem::Simulation &sim, const SceneState &scene_state)
  {
    if (!due(sim))
      return;
    write(sim, scene_state);
    if (stop_requested_)
      throw Interrupted("stopped by a signal at step " + std::to_string(sim.step()) +
                        " after writing " + latest().string() + "; continue with --resume " +
                        dir_.parent_path().string());
  }

  void
  Checkpointer::write(const dem::Simulation &sim, const SceneState &scene_state)
  {
    dem::ByteWriter scene;
    scene_state(scene);
    std::ostringstream sim_out;
    sim.write_checkpoint(sim_out); // collective
    std::string error;
    if (rank_ == 0)
      {
        int ranks;
        MPI_Comm_size(comm_, &ranks);
        dem::ByteWriter w;
        for (const char ch : file_magic)
          w.put(ch);
        w.put(file_version);
        w.put(static_cast<std::uint32_t>(ranks));
        w.put(static_cast<std::uint64_t>(sim.step()));
        w.put(scene_);
        w.put(parameters_);
        w.put(std::string(CAIRN_GIT_REVISION));
        w.put(phase_);
        w.put_bytes(scene.bytes());
        const std::string s = sim_out.str();
        w.put_bytes(std::vector<char>(s.begin(), s.end()));
        w.put(dem::fnv1a(w.bytes().data(), w.bytes().size()));
        std::error_code ec;
        std::filesystem::create_directories(dir_, ec);
        const auto tmp = dir_ / "checkpoint.bin.tmp";
        if (ec)
          error = "checkpoint: cannot create " + dir_.string() + " (" + ec.message() + ")";
        else if (const std::string why = write_synced(tmp, w.bytes()); !why.empty())
          {
            std::filesystem::remove(tmp, ec);
            error = "checkpoint: cannot write " + tmp.string() + " (" + why + ")" +
                    (std::filesystem::exists(latest()) ? "; the previous checkpoint is kept" : "");
          }
        else
          {
            if (std::filesystem::exists(latest()))
              std::filesystem::rename(latest(), dir_ / "checkpoint.1.bin", ec);
            if (!ec)
              std::filesystem::rename(tmp, latest(), ec);
            if (ec)
              error = "checkpoint: cannot rename " + tmp.string() + " (" + ec.message() + ")";
            sync_directory(dir_);
            last_size_ = w.bytes().size();
          }
      }
    broadcast(error, comm_);
    if (!error.empty())
      throw std::runtime_error(error);
    ++written_;
    last_step_ = sim.step();
    last_time_ = std::chrono::steady_clock::now();
  }
} // namespace cairn
