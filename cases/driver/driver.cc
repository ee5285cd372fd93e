#include "driver.h"

#include <deal.II/base/conditional_ostream.h>
#include <deal.II/base/exceptions.h>
#include <deal.II/base/mpi.h>
#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/utilities.h>

#include <cairn/revision.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "checkpoint.h"
#include "dem/error.h"
#include "scene.h"
#include "summary.h"

namespace cairn
{
  namespace
  {
    const char *usage =
      "usage: cairn CASE.prm|CASE.json [--set \"subsection/.../name=value\"]... [--output DIR]\n"
      "       cairn CASE.prm [--set ...]... --resume DIR   (continue from DIR/checkpoint)\n"
      "       cairn --print-parameters [CASE.prm | --scene NAME]\n"
      "       cairn --list-scenes\n"
      "       cairn --help\n"
      "\n"
      "Runs the scene named by the case file's first entry `set scene = NAME`, writes\n"
      "DIR/summary.json (default DIR: out/<case file name>), CSV histories and plots.\n"
      "--set overrides one parameter; the path is the subsections joined by '/', then the\n"
      "parameter name, e.g. --set \"Contact/normal stiffness=1e9\". Exit codes: 0 ok, 2 bad\n"
      "input, 1 failure during the run, 3 stopped by SIGTERM/SIGINT after a final checkpoint\n"
      "(resumable scenes; continue with --resume DIR).\n";

    /// deal.II exceptions are multi-line; keep the user-facing part on one line.
    std::string
    one_line_text(std::string s)
    {
      if (const auto p = s.find("Additional information:"); p != std::string::npos)
        s = s.substr(p + 23);
      if (const auto p = s.find("Stacktrace:"); p != std::string::npos)
        s = s.substr(0, p);
      // Whitespace (also \v, \f) becomes one space, other control characters (from a binary
      // case file echoed by deal.II) '?': one line, safe on a terminal.
      std::string out;
      bool        space = false;
      for (const char c : s)
        {
          if (c == '\n' || c == '\t' || c == ' ' || c == '\r' || c == '\v' || c == '\f')
            space = !out.empty();
          else
            {
              if (space)
                out += ' ';
              const auto u = static_cast<unsigned char>(c);
              out += u < 0x20 || u == 0x7f ? '?' : c;
              space = false;
            }
        }
      // Strip deal.II's separator lines (runs of 8 to 100 '-'; longer runs are the user's
      // text). By hand: std::regex recurses once per character and would overflow the stack
      // on a 10^6-character run.
      {
        std::string kept;
        for (std::size_t i = 0; i < out.size();)
          {
            std::size_t j = i + 1;
            if (out[i] == '-')
              while (j < out.size() && out[j] == '-')
                ++j;
            if (out[i] != '-' || j - i < 8 || j - i > 100)
              kept.append(out, i, j - i);
            i = j;
          }
        out = std::move(kept);
      }
      while (!out.empty() && out.back() == ' ')
        out.pop_back();
      while (!out.empty() && out.front() == ' ')
        out.erase(out.begin());
      return out;
    }
    std::string
    one_line(const std::exception &e)
    {
      return one_line_text(e.what());
    }

    /// An error line stays readable whatever the input: every word longer than 80 characters
    /// (a 1 MB value or name echoed by deal.II) is cut to its first 40 and last 30 characters
    /// (a long path keeps its file name) and its length.
    std::string
    shorten_words(const std::string &msg)
    {
      constexpr std::size_t max_word = 80, head = 40, tail = 30;
      std::string           out;
      std::size_t           start = 0;
      while (start < msg.size())
        {
          const auto end  = std::min(msg.find(' ', start), msg.size());
          const auto word = msg.substr(start, end - start);
          if (word.size() > max_word)
            out += word.substr(0, head) + "..." + word.substr(word.size() - tail) + " (" +
                   std::to_string(word.size()) + " characters)";
          else
            out += word;
          if (end < msg.size())
            out += ' ';
          start = end + 1;
        }
      return out;
    }

    const SceneInfo *
    find_scene(const std::string &name)
    {
      for (const auto &s : scene_registry())
        if (s.name == name)
          return &s;
      return nullptr;
    }

    std::string
    scene_names()
    {
      std::string s;
      for (const auto &info : scene_registry())
        s += (s.empty() ? "" : ", ") + info.name;
      return s;
    }

    bool
    is_space(char c)
    {
      return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\f' || c == '\v';
    }
    bool
    is_name_char(char c)
    {
      return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') ||
             c == '_' || c == '-';
    }
    std::size_t
    skip_space(const std::string &t, std::size_t i)
    {
      while (i < t.size() && is_space(t[i]))
        ++i;
      return i;
    }
    /// The name [A-Za-z0-9_-]+ at t[i], empty if none; i moves past it.
    std::string
    take_name(const std::string &t, std::size_t &i)
    {
      const std::size_t start = i;
      while (i < t.size() && is_name_char(t[i]))
        ++i;
      return t.substr(start, i - start);
    }

    /// `set scene = NAME` at the start of a line (after blanks), as in a .prm file.
    std::string
    prm_scene(const std::string &t)
    {
      for (std::size_t line = 0; line < t.size();)
        {
          std::size_t i = skip_space(t, line);
          if (t.compare(i, 3, "set") == 0 && i + 3 < t.size() && is_space(t[i + 3]))
            {
              i = skip_space(t, i + 3);
              if (t.compare(i, 5, "scene") == 0)
                {
                  i = skip_space(t, i + 5);
                  if (i < t.size() && t[i] == '=')
                    {
                      i = skip_space(t, i + 1);
                      if (auto name = take_name(t, i); !name.empty())
                        return name;
                    }
                }
            }
          const auto nl = t.find('\n', line);
          line          = nl == std::string::npos ? t.size() : nl + 1;
        }
      return "";
    }

    /// "scene": "NAME" or "scene": {... "value": "NAME"}, as in a .json file.
    std::string
    json_scene(const std::string &t)
    {
      for (auto k = t.find("\"scene\""); k != std::string::npos; k = t.find("\"scene\"", k + 1))
        {
          std::size_t i = skip_space(t, k + 7);
          if (i >= t.size() || t[i] != ':')
            continue;
          i = skip_space(t, i + 1);
          if (i < t.size() && t[i] == '{')
            {
              const auto close = t.find('}', i);
              const auto value = t.find("\"value\"", i);
              if (value == std::string::npos || value > close)
                continue;
              i = skip_space(t, value + 7);
              if (i >= t.size() || t[i] != ':')
                continue;
              i = skip_space(t, i + 1);
            }
          if (i >= t.size() || t[i] != '"')
            continue;
          ++i;
          auto name = take_name(t, i);
          if (!name.empty() && i < t.size() && t[i] == '"')
            return name;
        }
      return "";
    }

    /// Deepest nesting of {} and [] outside strings in a JSON text. The JSON reader behind
    /// ParameterHandler::parse_input_from_json (boost::property_tree) recurses once per level
    /// and overflows the stack on 10^5 nested brackets; deeper input is refused before it is
    /// parsed.
    constexpr std::size_t max_json_depth = 64;
    std::size_t
    json_depth(const std::string &t)
    {
      std::size_t depth = 0, deepest = 0;
      bool        in_string = false;
      for (std::size_t i = 0; i < t.size(); ++i)
        {
          const char c = t[i];
          if (in_string)
            {
              if (c == '\\')
                ++i;
              else if (c == '"')
                in_string = false;
            }
          else if (c == '"')
            in_string = true;
          else if (c == '{' || c == '[')
            deepest = std::max(deepest, ++depth);
          else if ((c == '}' || c == ']') && depth > 0)
            --depth;
        }
      return deepest;
    }

    /// The scene named in a case file: `set scene = NAME` (prm) or "scene": "NAME" (json).
    /// Scanned by hand: std::regex recurses once per character and would overflow the stack on
    /// a case file with a 10^6-character scene name.
    std::string
    scene_of_file(const std::string &file)
    {
      std::ifstream in(file);
      if (!in)
        throw InputError("case file " + file + ": cannot be opened");
      std::stringstream buf;
      buf << in.rdbuf();
      const std::string text = buf.str();
      if (auto name = prm_scene(text); !name.empty())
        return name;
      if (auto name = json_scene(text); !name.empty())
        return name;
      throw InputError("case file " + file +
                       ": no `set scene = NAME` entry (scenes: " + scene_names() + ")");
    }

    void
    apply_set(dealii::ParameterHandler &prm, const std::string &assignment)
    {
      const auto eq = assignment.find('=');
      if (eq == std::string::npos || eq == 0)
        throw InputError("--set \"" + assignment + "\": expected \"subsection/.../name=value\"");
      std::string              path  = dealii::Utilities::trim(assignment.substr(0, eq));
      std::string              value = dealii::Utilities::trim(assignment.substr(eq + 1));
      std::vector<std::string> parts;
      std::size_t              start = 0;
      while (true)
        {
          const auto slash = path.find('/', start);
          parts.push_back(dealii::Utilities::trim(path.substr(start, slash - start)));
          if (slash == std::string::npos)
            break;
          start = slash + 1;
        }
      for (const auto &p : parts)
        if (p.empty())
          throw InputError("--set \"" + assignment + "\": empty component in the path");
      // Walk the subsections through the JSON tree of declared entries, so that an unknown
      // path is reported as such (deal.II would create nothing and throw a long message).
      std::ostringstream tree;
      prm.print_parameters(tree, dealii::ParameterHandler::ShortJSON);
      const std::string name = parts.back();
      parts.pop_back();
      std::size_t entered = 0;
      try
        {
          for (const auto &p : parts)
            {
              prm.enter_subsection(p);
              ++entered;
            }
          prm.set(name, value);
        }
      catch (const std::exception &e)
        {
          for (; entered > 0; --entered)
            prm.leave_subsection();
          const std::string msg = one_line(e);
          if (msg.find("pattern") != std::string::npos || msg.find("match") != std::string::npos)
            throw InputError(path + ": the value \"" + value + "\" is not allowed (" + msg + ")");
          throw InputError(path + ": no such parameter (see cairn --print-parameters)");
        }
      for (; entered > 0; --entered)
        prm.leave_subsection();
    }

    /// Free space below which a run does not start: a full disk is reported before the run,
    /// not when its first output is lost. 1 MiB is less than the smallest scene writes
    /// (summary, parameters, histories, plots); larger outputs that do not fit are reported
    /// when their write fails.
    constexpr std::uintmax_t minimum_free_bytes = 1 << 20;

    /// Creates the output directory and writes a probe file, so that an unwritable or full
    /// output directory fails before the run.
    void
    check_writable(const std::filesystem::path &dir)
    {
      std::error_code ec;
      std::filesystem::create_directories(dir, ec);
      if (ec)
        throw InputError("--output " + dir.string() + ": cannot create the directory (" +
                         ec.message() + ")");
      const auto        space = std::filesystem::space(dir, ec);
      const bool        full  = !ec && space.available < minimum_free_bytes;
      const std::string free_text =
        full ? std::to_string(space.available / 1024) + " KiB free on its file system" : "";
      const auto    probe = dir / ".cairn-write-test";
      std::ofstream f(probe);
      f << "x";
      f.close();
      std::filesystem::remove(probe, ec);
      if (!f)
        throw InputError("--output " + dir.string() + ": the directory is not writable" +
                         (full ? " (" + free_text + ")" : ""));
      if (full)
        throw InputError("--output " + dir.string() + ": only " + free_text +
                         " (a run needs at least " + std::to_string(minimum_free_bytes / 1024) +
                         " KiB)");
    }

    std::string
    compiler()
    {
#if defined(__clang__)
      return "clang " __clang_version__;
#elif defined(__GNUC__)
      return "gcc " __VERSION__;
#else
      return "unknown";
#endif
    }
  } // namespace

  namespace
  {
    /**
     * After a scene's run(): every rank learns whether any rank failed, and the message of the
     * first failing rank is printed once. A failure on some ranks only (a file that rank 0
     * cannot write, an error while others wait in a collective) would hang the others: a
     * failing rank waits up to 10 s for all ranks to arrive here (a non-blocking barrier on a
     * duplicate communicator), else prints its message, flushes and calls MPI_Abort.
     * Returns the exit code of the first failing rank (0 if none).
     */
    int
    agree_on_failure(MPI_Comm comm, MPI_Comm errors, int code, const std::string &message)
    {
      int rank, ranks;
      MPI_Comm_rank(comm, &rank);
      MPI_Comm_size(comm, &ranks);
      auto print = [&](const std::string &m) {
        std::cerr << "cairn: " << (code == exit_interrupted ? "" : "error: ")
                  << shorten_words(one_line_text(m)) << std::endl;
      };
      if (ranks == 1)
        {
          if (code != 0)
            print(message);
          return code;
        }
      MPI_Request request;
      MPI_Ibarrier(errors, &request);
      if (code == 0)
        MPI_Wait(&request, MPI_STATUS_IGNORE);
      else
        {
          const auto t0   = std::chrono::steady_clock::now();
          int        done = 0;
          while (!done)
            {
              MPI_Test(&request, &done, MPI_STATUS_IGNORE);
              if (done)
                break;
              if (std::chrono::steady_clock::now() - t0 > std::chrono::seconds(10))
                {
                  print(message + " (rank " + std::to_string(rank) + "; stopping all ranks)");
                  std::cout << std::flush;
                  MPI_Abort(comm, code);
                }
              ::usleep(1000);
            }
        }
      int mine = code != 0 ? rank : ranks, first = ranks;
      MPI_Allreduce(&mine, &first, 1, MPI_INT, MPI_MIN, errors);
      if (first == ranks)
        return 0;
      int first_code = code;
      MPI_Bcast(&first_code, 1, MPI_INT, first, errors);
      if (rank == first)
        print(message);
      return first_code;
    }
  } // namespace

  int
  run_driver(int argc, char **argv, MPI_Comm comm)
  {
    const int                  rank  = dealii::Utilities::MPI::this_mpi_process(comm);
    const int                  ranks = dealii::Utilities::MPI::n_mpi_processes(comm);
    dealii::ConditionalOStream pcout(std::cout, rank == 0);
    auto                       fail = [&](const std::string &msg, int code) {
      if (rank == 0)
        std::cerr << "cairn: error: " << shorten_words(one_line_text(msg)) << std::endl;
      return code;
    };

    std::string              case_file, output, scene_name, resume;
    std::vector<std::string> sets;
    bool                     print_parameters = false;
    try
      {
        for (int a = 1; a < argc; ++a)
          {
            const std::string arg  = argv[a];
            auto              next = [&](const std::string &opt) {
              if (a + 1 >= argc)
                throw InputError(opt + ": needs a value");
              return std::string(argv[++a]);
            };
            if (arg == "--help" || arg == "-h")
              {
                pcout << usage << "\nscenes:\n";
                for (const auto &s : scene_registry())
                  pcout << "  " << s.name << ": " << s.description << "\n";
                return 0;
              }
            else if (arg == "--list-scenes")
              {
                for (const auto &s : scene_registry())
                  pcout << s.name << "\t" << s.description << "\n";
                return 0;
              }
            else if (arg == "--print-parameters")
              print_parameters = true;
            else if (arg == "--set")
              sets.push_back(next(arg));
            else if (arg.rfind("--set=", 0) == 0)
              sets.push_back(arg.substr(6));
            else if (arg == "--output")
              output = next(arg);
            else if (arg == "--resume")
              resume = next(arg);
            else if (arg == "--scene")
              scene_name = next(arg);
            else if (!arg.empty() && arg[0] == '-')
              throw InputError(arg + ": unknown option (see cairn --help)");
            else if (case_file.empty())
              case_file = arg;
            else
              throw InputError(arg + ": only one case file can be given");
          }
        if (case_file.empty() && scene_name.empty())
          throw InputError("no case file given (see cairn --help)");
        if (!case_file.empty())
          {
            if (!std::filesystem::is_regular_file(case_file))
              throw InputError("case file " + case_file + ": no such file");
            const std::string in_file = scene_of_file(case_file);
            if (!scene_name.empty() && scene_name != in_file)
              throw InputError("--scene " + scene_name + ": the case file is for scene " + in_file);
            scene_name = in_file;
          }
        const SceneInfo *info = find_scene(scene_name);
        if (!info)
          throw InputError("scene: unknown scene \"" + scene_name + "\" (scenes: " + scene_names() +
                           ")");

        auto                     scene = info->make();
        dealii::ParameterHandler prm;
        prm.declare_entry("scene",
                          scene_name,
                          dealii::Patterns::Anything(),
                          "The scene this case runs (fixed by the case file).");
        scene->declare_parameters(prm);
        CheckpointSettings checkpoint_settings;
        if (scene->resumable())
          checkpoint_block(checkpoint_settings).declare(prm);

        if (!case_file.empty())
          {
            try
              {
                const bool json =
                  case_file.size() > 5 && case_file.substr(case_file.size() - 5) == ".json";
                if (json)
                  {
                    std::ifstream     in(case_file);
                    std::stringstream text;
                    text << in.rdbuf();
                    if (json_depth(text.str()) > max_json_depth)
                      throw InputError("nested deeper than " + std::to_string(max_json_depth) +
                                       " levels (parameter files have a few)");
                    prm.parse_input_from_json(text, false);
                  }
                else
                  prm.parse_input(case_file, "", false, false);
              }
            catch (const std::exception &e)
              {
                // deal.II repeats the file name ("Line <3> of file <F>: ..."); keep one.
                std::string msg = one_line(e);
                for (const std::string &dup :
                     {" of file <" + case_file + ">", " of file <" + case_file})
                  if (const auto p = msg.find(dup); p != std::string::npos)
                    msg.erase(p, dup.size());
                throw InputError(case_file + ": " + msg);
              }
          }
        for (const auto &s : sets)
          apply_set(prm, s);
        if (prm.get("scene") != scene_name)
          throw InputError("scene: cannot be changed by --set");

        if (print_parameters)
          {
            if (rank == 0)
              prm.print_parameters(std::cout, dealii::ParameterHandler::PRM);
            return 0;
          }

        scene->parse_parameters(prm);
        if (scene->resumable())
          checkpoint_block(checkpoint_settings).parse(prm);
        else if (!resume.empty())
          throw InputError("--resume: scene " + scene_name +
                           " cannot be resumed (resumable scenes: lab, deposition)");
        if (!resume.empty() && !output.empty() &&
            std::filesystem::weakly_canonical(output) != std::filesystem::weakly_canonical(resume))
          throw InputError("--output " + output +
                           ": a resumed run writes into its --resume "
                           "directory " +
                           resume);
        if (!resume.empty() && !std::filesystem::is_directory(resume))
          throw InputError("--resume " + resume + ": no such directory");
        if (!resume.empty())
          output = resume;

        const std::filesystem::path out =
          !output.empty() ? std::filesystem::path(output) :
                            std::filesystem::path("out") / std::filesystem::path(case_file).stem();
        int         ok = 1;
        std::string writable_error;
        if (rank == 0)
          {
            try
              {
                check_writable(out);
                // Written here, before the run and before the other ranks are told that the
                // output is usable: a failure stops every rank.
                std::ofstream used(out / "parameters.prm");
                prm.print_parameters(used, dealii::ParameterHandler::ShortPRM);
                used.close();
                if (!used)
                  throw InputError("--output " + out.string() + ": cannot write " +
                                   (out / "parameters.prm").string());
              }
            catch (const InputError &e)
              {
                ok             = 0;
                writable_error = e.what();
              }
          }
        MPI_Bcast(&ok, 1, MPI_INT, 0, comm);
        if (!ok)
          throw InputError(rank == 0 ? writable_error : "output directory not writable");
        MPI_Barrier(comm);

        std::unique_ptr<Checkpointer> checkpointer;
        if (scene->resumable())
          {
            std::ostringstream used;
            prm.print_parameters(used, dealii::ParameterHandler::ShortPRM);
            checkpointer = std::make_unique<Checkpointer>(comm,
                                                          out,
                                                          checkpoint_settings,
                                                          scene_name,
                                                          used.str(),
                                                          resume,
                                                          scene->reading_parameters());
          }

        Summary summary;
        summary.set("scene", scene_name);
        summary.set("case_file", case_file);
        if (checkpointer && checkpointer->resuming())
          summary.set("resumed_from_step", static_cast<long>(checkpointer->resumed_step()));

        pcout << "cairn: scene " << scene_name << " on " << ranks << " rank"
              << (ranks > 1 ? "s" : "") << ", output in " << out.string() << std::endl;
        const auto t0 = std::chrono::steady_clock::now();
        RunContext ctx{comm, out, pcout, checkpointer.get()};
        // A communicator of its own for agreeing on failures after the run (made here, by all
        // ranks: a collective at the time of a failure could meet another collective).
        MPI_Comm errors = MPI_COMM_NULL;
        if (ranks > 1)
          MPI_Comm_dup(comm, &errors);
        int         code = 0;
        std::string message;
        try
          {
            scene->run(ctx, summary);
          }
        catch (const Interrupted &e)
          {
            code    = exit_interrupted;
            message = e.what();
          }
        catch (const InputError &e)
          {
            code    = 2;
            message = e.what();
          }
        catch (const std::exception &e)
          {
            code    = 1;
            message = one_line(e);
          }
        code = agree_on_failure(comm, errors, code, message);
        if (errors != MPI_COMM_NULL)
          MPI_Comm_free(&errors);
        const double wall =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        summary.set("status",
                    code == 0                ? "ok" :
                    code == exit_interrupted ? "interrupted" :
                                               "failed");
        if (checkpointer && checkpointer->written() > 0)
          {
            summary.set("checkpoints_written", checkpointer->written());
            summary.set("checkpoint_bytes", static_cast<long>(checkpointer->last_size()));
          }
        summary.set("wall_s", wall);
        summary.set("ranks", ranks);
        summary.set("git_revision", CAIRN_GIT_REVISION);
        summary.set("compiler", compiler());
        {
          std::ostringstream params;
          prm.print_parameters(params, dealii::ParameterHandler::ShortJSON);
          summary.set_raw("parameters", params.str());
        }
        if (rank == 0)
          summary.write((out / "summary.json").string());
        if (code == 0)
          pcout << "cairn: done in " << wall << " s; " << (out / "summary.json").string()
                << std::endl;
        return code;
      }
    catch (const InputError &e)
      {
        return fail(e.what(), 2);
      }
    catch (const std::exception &e)
      {
        return fail(one_line(e), 1);
      }
  }
} // namespace cairn
