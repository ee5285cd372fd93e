#include "driver.h"

#include <deal.II/base/conditional_ostream.h>
#include <deal.II/base/exceptions.h>
#include <deal.II/base/mpi.h>
#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/utilities.h>

#include <cairn/revision.h>

#include <chrono>
#include <fstream>
#include <iostream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "dem/error.h"
#include "scene.h"
#include "summary.h"

namespace cairn
{
  namespace
  {
    const char *usage =
      "usage: cairn CASE.prm|CASE.json [--set \"subsection/.../name=value\"]... [--output DIR]\n"
      "       cairn --print-parameters [CASE.prm | --scene NAME]\n"
      "       cairn --list-scenes\n"
      "       cairn --help\n"
      "\n"
      "Runs the scene named by the case file's first entry `set scene = NAME`, writes\n"
      "DIR/summary.json (default DIR: out/<case file name>), CSV histories and plots.\n"
      "--set overrides one parameter; the path is the subsections joined by '/', then the\n"
      "parameter name, e.g. --set \"Contact/normal stiffness=1e9\". Exit codes: 0 ok, 2 bad\n"
      "input, 1 failure during the run.\n";

    /// deal.II exceptions are multi-line; keep the user-facing part on one line.
    std::string one_line(const std::exception &e)
    {
      std::string s = e.what();
      if (const auto p = s.find("Additional information:"); p != std::string::npos)
        s = s.substr(p + 23);
      if (const auto p = s.find("Stacktrace:"); p != std::string::npos)
        s = s.substr(0, p);
      std::string out;
      bool        space = false;
      for (const char c : s)
        {
          if (c == '\n' || c == '\t' || c == ' ' || c == '\r')
            space = !out.empty();
          else
            {
              if (space)
                out += ' ';
              out += c;
              space = false;
            }
        }
      // Strip deal.II's separator lines.
      out = std::regex_replace(out, std::regex("-{8,}"), "");
      while (!out.empty() && out.back() == ' ')
        out.pop_back();
      while (!out.empty() && out.front() == ' ')
        out.erase(out.begin());
      return out;
    }

    const SceneInfo *find_scene(const std::string &name)
    {
      for (const auto &s : scene_registry())
        if (s.name == name)
          return &s;
      return nullptr;
    }

    std::string scene_names()
    {
      std::string s;
      for (const auto &info : scene_registry())
        s += (s.empty() ? "" : ", ") + info.name;
      return s;
    }

    /// The scene named in a case file: `set scene = NAME` (prm) or "scene": "NAME" (json).
    std::string scene_of_file(const std::string &file)
    {
      std::ifstream in(file);
      if (!in)
        throw InputError("case file " + file + ": cannot be opened");
      std::stringstream buf;
      buf << in.rdbuf();
      const std::string text = buf.str();
      std::smatch       m;
      static const std::regex prm("(^|\\n)\\s*set\\s+scene\\s*=\\s*([A-Za-z0-9_\\-]+)");
      static const std::regex json("\"scene\"\\s*:\\s*(\\{[^}]*\"value\"\\s*:\\s*)?\"([A-Za-z0-9_\\-]+)\"");
      if (std::regex_search(text, m, prm) || std::regex_search(text, m, json))
        return m[2];
      throw InputError("case file " + file + ": no `set scene = NAME` entry (scenes: " +
                       scene_names() + ")");
    }

    void apply_set(dealii::ParameterHandler &prm, const std::string &assignment)
    {
      const auto eq = assignment.find('=');
      if (eq == std::string::npos || eq == 0)
        throw InputError("--set \"" + assignment +
                         "\": expected \"subsection/.../name=value\"");
      std::string path  = dealii::Utilities::trim(assignment.substr(0, eq));
      std::string value = dealii::Utilities::trim(assignment.substr(eq + 1));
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

    /// Writes a probe file so that an unwritable output directory fails before the run.
    void check_writable(const std::filesystem::path &dir)
    {
      std::error_code ec;
      std::filesystem::create_directories(dir, ec);
      if (ec)
        throw InputError("--output " + dir.string() + ": cannot create the directory (" +
                         ec.message() + ")");
      const auto    probe = dir / ".cairn-write-test";
      std::ofstream f(probe);
      f << "x";
      f.close();
      if (!f)
        throw InputError("--output " + dir.string() + ": the directory is not writable");
      std::filesystem::remove(probe, ec);
    }

    std::string compiler()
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

  int run_driver(int argc, char **argv, MPI_Comm comm)
  {
    const int rank  = dealii::Utilities::MPI::this_mpi_process(comm);
    const int ranks = dealii::Utilities::MPI::n_mpi_processes(comm);
    dealii::ConditionalOStream pcout(std::cout, rank == 0);
    auto fail = [&](const std::string &msg, int code) {
      if (rank == 0)
        std::cerr << "cairn: error: " << msg << std::endl;
      return code;
    };

    std::string              case_file, output, scene_name;
    std::vector<std::string> sets;
    bool                     print_parameters = false;
    try
      {
        for (int a = 1; a < argc; ++a)
          {
            const std::string arg = argv[a];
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
              throw InputError("--scene " + scene_name + ": the case file is for scene " +
                               in_file);
            scene_name = in_file;
          }
        const SceneInfo *info = find_scene(scene_name);
        if (!info)
          throw InputError("scene: unknown scene \"" + scene_name + "\" (scenes: " +
                           scene_names() + ")");

        auto                     scene = info->make();
        dealii::ParameterHandler prm;
        prm.declare_entry("scene", scene_name, dealii::Patterns::Anything(),
                          "The scene this case runs (fixed by the case file).");
        scene->declare_parameters(prm);

        if (!case_file.empty())
          {
            try
              {
                const bool json = case_file.size() > 5 &&
                                  case_file.substr(case_file.size() - 5) == ".json";
                if (json)
                  {
                    std::ifstream in(case_file);
                    prm.parse_input_from_json(in, false);
                  }
                else
                  prm.parse_input(case_file, "", false, false);
              }
            catch (const std::exception &e)
              {
                throw InputError(case_file + ": " + one_line(e));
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

        const std::filesystem::path out =
          !output.empty() ? std::filesystem::path(output)
                          : std::filesystem::path("out") /
                              std::filesystem::path(case_file).stem();
        int ok = 1;
        std::string writable_error;
        if (rank == 0)
          {
            try
              {
                check_writable(out);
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

        Summary summary;
        summary.set("scene", scene_name);
        summary.set("case_file", case_file);
        if (rank == 0)
          {
            std::ofstream used(out / "parameters.prm");
            prm.print_parameters(used, dealii::ParameterHandler::ShortPRM);
          }

        pcout << "cairn: scene " << scene_name << " on " << ranks << " rank"
              << (ranks > 1 ? "s" : "") << ", output in " << out.string() << std::endl;
        const auto t0 = std::chrono::steady_clock::now();
        RunContext ctx{comm, out, pcout};
        int        code = 0;
        try
          {
            scene->run(ctx, summary);
          }
        catch (const InputError &e)
          {
            code = fail(e.what(), 2);
          }
        catch (const std::exception &e)
          {
            code = fail(one_line(e), 1);
          }
        const double wall =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        summary.set("status", code == 0 ? "ok" : "failed");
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
