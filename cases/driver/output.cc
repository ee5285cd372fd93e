#include "output.h"

#include <sys/resource.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <limits>
#include <sstream>
#include <unordered_map>

#include "dem/error.h"

namespace cairn
{
  namespace
  {
    int
    rank_of(MPI_Comm comm)
    {
      int r;
      MPI_Comm_rank(comm, &r);
      return r;
    }

    std::string
    num(double v, int precision = 4)
    {
      char buf[32];
      std::snprintf(buf, sizeof buf, "%.*g", precision, v);
      return buf;
    }
  } // namespace

  void
  check_written(std::ostream &out, const std::filesystem::path &path)
  {
    errno = 0;
    out.flush();
    if (!out)
      throw std::runtime_error("output: cannot write " + path.string() + " (" +
                               (errno != 0 ? std::strerror(errno) : "write failed") + ")");
  }

  CsvWriter::CsvWriter(const std::filesystem::path    &path,
                       const std::vector<std::string> &columns,
                       MPI_Comm                        comm)
    : path_(path)
    , active_(rank_of(comm) == 0)
    , n_(columns.size())
  {
    if (!active_)
      return;
    out_.open(path);
    if (!out_)
      throw InputError("output: cannot write " + path.string());
    for (std::size_t i = 0; i < columns.size(); ++i)
      out_ << (i ? "," : "") << columns[i];
    out_ << "\n";
    check();
  }

  CsvWriter::CsvWriter(const std::filesystem::path &path, MPI_Comm comm, std::uint64_t bytes)
    : path_(path)
    , active_(rank_of(comm) == 0)
    , n_(0)
  {
    if (!active_)
      return;
    std::error_code ec;
    if (!std::filesystem::exists(path) || std::filesystem::file_size(path, ec) < bytes)
      throw std::runtime_error("resume: " + path.string() +
                               " is missing or shorter than at the checkpoint");
    std::filesystem::resize_file(path, bytes, ec);
    if (ec)
      throw std::runtime_error("resume: cannot cut " + path.string() + " (" + ec.message() + ")");
    out_.open(path, std::ios::app);
    if (!out_)
      throw std::runtime_error("output: cannot write " + path.string());
  }

  void
  CsvWriter::check()
  {
    check_written(out_, path_);
  }

  std::uint64_t
  CsvWriter::bytes()
  {
    return active_ ? static_cast<std::uint64_t>(out_.tellp()) : 0;
  }

  void
  write_balls_csv(const std::filesystem::path &path, const std::vector<dem::Balls::Record> &balls)
  {
    std::ofstream f(path);
    f << "id,x,y,vx,vy,omega,theta,radius\n";
    char buf[256];
    for (const auto &b : balls)
      {
        std::snprintf(buf,
                      sizeof buf,
                      "%lld,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n",
                      static_cast<long long>(b.id),
                      b.x.x(),
                      b.x.y(),
                      b.v.x(),
                      b.v.y(),
                      b.omega,
                      b.theta,
                      b.radius);
        f << buf;
      }
    check_written(f, path);
  }

  void
  CsvWriter::row(const std::vector<double> &values)
  {
    if (!active_)
      return;
    char buf[32];
    for (std::size_t i = 0; i < values.size(); ++i)
      {
        std::snprintf(buf, sizeof buf, "%.12g", values[i]);
        out_ << (i ? "," : "") << buf;
      }
    out_ << "\n";
    check();
  }

  void
  write_svg_plot(const std::filesystem::path   &path,
                 const PlotAxes                &axes,
                 const std::vector<PlotSeries> &series)
  {
    const double W = 720, H = 480, left = 80, right = 180, top = 40, bottom = 60;
    auto         tx = [&](double v) { return axes.log_x ? std::log10(std::max(v, 1e-300)) : v; };
    auto         ty = [&](double v) { return axes.log_y ? std::log10(std::max(v, 1e-300)) : v; };
    double       x0 = std::numeric_limits<double>::max(), x1 = -x0, y0 = x0, y1 = -x0;
    for (const auto &s : series)
      for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i)
        {
          if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i]))
            continue;
          if ((axes.log_x && s.x[i] <= 0) || (axes.log_y && s.y[i] <= 0))
            continue;
          x0 = std::min(x0, tx(s.x[i]));
          x1 = std::max(x1, tx(s.x[i]));
          y0 = std::min(y0, ty(s.y[i]));
          y1 = std::max(y1, ty(s.y[i]));
        }
    if (!(x1 >= x0))
      x0 = 0, x1 = 1;
    if (!(y1 >= y0))
      y0 = 0, y1 = 1;
    if (x1 == x0)
      x1 = x0 + 1;
    if (y1 == y0)
      {
        const double d = std::abs(y0) > 0 ? 0.05 * std::abs(y0) : 1;
        y0 -= d;
        y1 += d;
      }
    const double pad = 0.04 * (y1 - y0);
    y0 -= pad;
    y1 += pad;
    const double       pw = W - left - right, ph = H - top - bottom;
    auto               px = [&](double v) { return left + (tx(v) - x0) / (x1 - x0) * pw; };
    auto               py = [&](double v) { return top + ph - (ty(v) - y0) / (y1 - y0) * ph; };
    static const char *colors[] = {
      "#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b", "#e377c2", "#17becf"};
    std::ostringstream svg;
    svg << "<svg xmlns='http://www.w3.org/2000/svg' width='" << W << "' height='" << H
        << "' font-family='sans-serif' font-size='12'>\n"
        << "<rect width='100%' height='100%' fill='white'/>\n"
        << "<text x='" << left + pw / 2 << "' y='22' text-anchor='middle' font-size='15'>"
        << axes.title << "</text>\n"
        << "<rect x='" << left << "' y='" << top << "' width='" << pw << "' height='" << ph
        << "' fill='none' stroke='black'/>\n";
    // Ticks: 5 intervals (decades on log axes).
    for (int k = 0; k <= 5; ++k)
      {
        const double fx = x0 + k * (x1 - x0) / 5, fy = y0 + k * (y1 - y0) / 5;
        const double X = left + k * pw / 5, Y = top + ph - k * ph / 5;
        svg << "<line x1='" << X << "' y1='" << top + ph << "' x2='" << X << "' y2='"
            << top + ph + 5 << "' stroke='black'/>"
            << "<text x='" << X << "' y='" << top + ph + 18 << "' text-anchor='middle'>"
            << num(axes.log_x ? std::pow(10, fx) : fx) << "</text>\n"
            << "<line x1='" << left - 5 << "' y1='" << Y << "' x2='" << left << "' y2='" << Y
            << "' stroke='black'/>"
            << "<line x1='" << left << "' y1='" << Y << "' x2='" << left + pw << "' y2='" << Y
            << "' stroke='#ddd'/>"
            << "<text x='" << left - 8 << "' y='" << Y + 4 << "' text-anchor='end'>"
            << num(axes.log_y ? std::pow(10, fy) : fy) << "</text>\n";
      }
    svg << "<text x='" << left + pw / 2 << "' y='" << H - 15 << "' text-anchor='middle'>"
        << axes.xlabel << "</text>\n"
        << "<text transform='translate(18," << top + ph / 2
        << ") rotate(-90)' text-anchor='middle'>" << axes.ylabel << "</text>\n";
    for (std::size_t s = 0; s < series.size(); ++s)
      {
        const auto        &ser   = series[s];
        const char        *color = colors[s % 8];
        std::ostringstream pts;
        for (std::size_t i = 0; i < ser.x.size() && i < ser.y.size(); ++i)
          {
            if (!std::isfinite(ser.x[i]) || !std::isfinite(ser.y[i]))
              continue;
            if ((axes.log_x && ser.x[i] <= 0) || (axes.log_y && ser.y[i] <= 0))
              continue;
            if (ser.markers)
              svg << "<circle cx='" << px(ser.x[i]) << "' cy='" << py(ser.y[i])
                  << "' r='3' fill='none' stroke='" << color << "'/>\n";
            else
              pts << px(ser.x[i]) << "," << py(ser.y[i]) << " ";
          }
        if (!ser.markers)
          svg << "<polyline fill='none' stroke='" << color << "' stroke-width='1.6'"
              << (ser.dashed ? " stroke-dasharray='6,4'" : "") << " points='" << pts.str()
              << "'/>\n";
        const double ly = top + 14 + 18 * s;
        svg << "<line x1='" << left + pw + 10 << "' y1='" << ly << "' x2='" << left + pw + 34
            << "' y2='" << ly << "' stroke='" << color << "' stroke-width='2'"
            << (ser.dashed ? " stroke-dasharray='6,4'" : "") << "/>"
            << "<text x='" << left + pw + 40 << "' y='" << ly + 4 << "'>" << ser.label
            << "</text>\n";
      }
    svg << "</svg>\n";
    std::ofstream f(path);
    f << svg.str();
    check_written(f, path);
  }

  void
  write_cracks_csv(const std::filesystem::path &path, const std::vector<dem::Crack> &cracks)
  {
    FILE *f = std::fopen(path.c_str(), "w");
    if (!f)
      throw InputError("output: cannot write " + path.string());
    std::fprintf(f, "step,t,x,y,angle_rad,length_m,mode,ball_a,ball_b\n");
    for (const auto &c : cracks)
      std::fprintf(f,
                   "%llu,%.9g,%.9g,%.9g,%.6g,%.6g,%s,%lld,%lld\n",
                   static_cast<unsigned long long>(c.step),
                   c.time,
                   c.x,
                   c.y,
                   c.angle,
                   c.length,
                   c.mode == dem::BondFailure::tension ? "tension" : "shear",
                   static_cast<long long>(c.ball_a),
                   static_cast<long long>(c.ball_b));
    const bool failed = std::fflush(f) != 0 || std::ferror(f);
    const int  err    = errno;
    if (std::fclose(f) != 0 || failed)
      throw std::runtime_error("output: cannot write " + path.string() + " (" +
                               std::strerror(failed ? err : errno) + ")");
  }

  void
  write_crack_map(const std::filesystem::path           &path,
                  const std::string                     &title,
                  const std::vector<dem::Balls::Record> &balls,
                  const std::vector<dem::Crack>         &cracks,
                  const dem::Vec2                       &lo,
                  const dem::Vec2                       &hi,
                  const std::string                     &overlay)
  {
    const double w = hi.x() - lo.x(), h = hi.y() - lo.y();
    const double scale = 700.0 / std::max(w, h);
    const double W = w * scale + 20, H = h * scale + 60;
    const auto   inside = [&](double x, double y, double margin) {
      return x + margin >= lo.x() && x - margin <= hi.x() && y + margin >= lo.y() &&
             y - margin <= hi.y();
    };
    std::ofstream f(path);
    f << "<svg xmlns='http://www.w3.org/2000/svg' width='" << W << "' height='" << H
      << "' font-family='sans-serif' font-size='13'>\n<rect width='100%' height='100%' "
         "fill='white'/>\n<text x='10' y='20'>"
      << title << "</text>\n<clipPath id='view'><rect x='" << lo.x() << "' y='" << lo.y()
      << "' width='" << w << "' height='" << h << "'/></clipPath>\n"
      << "<g transform='translate(10," << H - 10 << ") scale(" << scale << "," << -scale
      << ") translate(" << -lo.x() << "," << -lo.y() << ")' clip-path='url(#view)'>\n";
    f << "<g fill='none' stroke='#bbb' stroke-width='" << 0.6 / scale << "'>\n";
    for (const auto &b : balls)
      if (inside(b.x.x(), b.x.y(), b.radius))
        f << "<circle cx='" << b.x.x() << "' cy='" << b.x.y() << "' r='" << b.radius << "'/>\n";
    f << "</g>\n";
    long nt = 0, ns = 0, out = 0;
    for (const auto &c : cracks)
      {
        if (!inside(c.x, c.y, c.length))
          {
            ++out;
            continue;
          }
        const double dx = 0.5 * c.length * std::cos(c.angle),
                     dy = 0.5 * c.length * std::sin(c.angle);
        const bool t    = c.mode == dem::BondFailure::tension;
        (t ? nt : ns) += 1;
        f << "<line x1='" << c.x - dx << "' y1='" << c.y - dy << "' x2='" << c.x + dx << "' y2='"
          << c.y + dy << "' stroke='" << (t ? "#d62728" : "#1f4fd6") << "' stroke-width='"
          << 2.0 / scale << "'/>\n";
      }
    f << overlay << "</g>\n<text x='10' y='40'><tspan fill='#d62728'>tension: " << nt
      << "</tspan>  <tspan fill='#1f4fd6'>shear: " << ns << "</tspan>"
      << (out > 0 ? "  (in view; " + std::to_string(out) + " more outside)" : std::string())
      << "</text>\n</svg>\n";
    check_written(f, path);
  }

  BallVtkSeries::BallVtkSeries(const std::filesystem::path &dir, MPI_Comm comm)
    : dir_(dir)
    , comm_(comm)
  {}

  void
  BallVtkSeries::write(const dem::Simulation &sim)
  {
    const auto balls = sim.gather_balls();
    if (rank_of(comm_) != 0)
      return;
    char name[64];
    std::snprintf(name, sizeof name, "balls_%05zu.vtu", entries_.size());
    std::ofstream     f(dir_ / name);
    const std::size_t n = balls.size();
    f << "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"0.1\">\n"
      << "<UnstructuredGrid><Piece NumberOfPoints=\"" << n << "\" NumberOfCells=\"" << n
      << "\">\n<Points><DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n";
    char buf[96];
    for (const auto &b : balls)
      {
        std::snprintf(buf, sizeof buf, "%.9g %.9g 0\n", b.x.x(), b.x.y());
        f << buf;
      }
    f << "</DataArray></Points>\n<Cells>\n"
      << "<DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n";
    for (std::size_t i = 0; i < n; ++i)
      f << i << "\n";
    f << "</DataArray>\n<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n";
    for (std::size_t i = 0; i < n; ++i)
      f << i + 1 << "\n";
    f << "</DataArray>\n<DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n";
    for (std::size_t i = 0; i < n; ++i)
      f << "1\n";
    f << "</DataArray>\n</Cells>\n<PointData Scalars=\"radius\" Vectors=\"velocity\">\n"
      << "<DataArray type=\"Float64\" Name=\"radius\" format=\"ascii\">\n";
    for (const auto &b : balls)
      {
        std::snprintf(buf, sizeof buf, "%.9g\n", b.radius);
        f << buf;
      }
    f << "</DataArray>\n<DataArray type=\"Float64\" Name=\"velocity\" NumberOfComponents=\"3\" "
         "format=\"ascii\">\n";
    for (const auto &b : balls)
      {
        std::snprintf(buf, sizeof buf, "%.9g %.9g 0\n", b.v.x(), b.v.y());
        f << buf;
      }
    f << "</DataArray>\n<DataArray type=\"Float64\" Name=\"rotation\" format=\"ascii\">\n";
    for (const auto &b : balls)
      {
        std::snprintf(buf, sizeof buf, "%.9g\n", b.theta);
        f << buf;
      }
    f << "</DataArray>\n<DataArray type=\"Int64\" Name=\"id\" format=\"ascii\">\n";
    for (const auto &b : balls)
      f << b.id << "\n";
    f << "</DataArray>\n</PointData>\n</Piece></UnstructuredGrid>\n</VTKFile>\n";
    check_written(f, dir_ / name);
    entries_.emplace_back(sim.time(), name);
    std::ofstream pvd(dir_ / "balls.pvd");
    pvd << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n<Collection>\n";
    for (const auto &e : entries_)
      pvd << "<DataSet timestep=\"" << e.first << "\" file=\"" << e.second << "\"/>\n";
    pvd << "</Collection>\n</VTKFile>\n";
    check_written(pvd, dir_ / "balls.pvd");
  }

  namespace
  {
    /// A .vtu of line cells: points, segments (pairs of point indices), double cell arrays.
    void
    write_line_vtu(const std::filesystem::path                                    &path,
                   const std::vector<dem::Vec2>                                   &points,
                   const std::vector<std::pair<std::size_t, std::size_t>>         &lines,
                   const std::vector<std::pair<std::string, std::vector<double>>> &cell_data)
    {
      std::ofstream f(path);
      f << "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"0.1\">\n"
        << "<UnstructuredGrid><Piece NumberOfPoints=\"" << points.size() << "\" NumberOfCells=\""
        << lines.size()
        << "\">\n<Points><DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n";
      char buf[96];
      for (const auto &p : points)
        {
          std::snprintf(buf, sizeof buf, "%.9g %.9g 0\n", p.x(), p.y());
          f << buf;
        }
      f << "</DataArray></Points>\n<Cells>\n"
        << "<DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n";
      for (const auto &l : lines)
        f << l.first << " " << l.second << "\n";
      f << "</DataArray>\n<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n";
      for (std::size_t k = 0; k < lines.size(); ++k)
        f << 2 * (k + 1) << "\n";
      f << "</DataArray>\n<DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n";
      for (std::size_t k = 0; k < lines.size(); ++k)
        f << "3\n"; // VTK_LINE
      f << "</DataArray>\n</Cells>\n<CellData>\n";
      for (const auto &[name, values] : cell_data)
        {
          f << "<DataArray type=\"Float64\" Name=\"" << name << "\" format=\"ascii\">\n";
          for (const double v : values)
            {
              std::snprintf(buf, sizeof buf, "%.9g\n", v);
              f << buf;
            }
          f << "</DataArray>\n";
        }
      f << "</CellData>\n</Piece></UnstructuredGrid>\n</VTKFile>\n";
    }

    void
    write_pvd(const std::filesystem::path                       &path,
              const std::vector<std::pair<double, std::string>> &entries)
    {
      std::ofstream pvd(path);
      pvd
        << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n<Collection>\n";
      for (const auto &e : entries)
        pvd << "<DataSet timestep=\"" << e.first << "\" file=\"" << e.second << "\"/>\n";
      pvd << "</Collection>\n</VTKFile>\n";
    }
  } // namespace

  BondVtkSeries::BondVtkSeries(const std::filesystem::path &dir, MPI_Comm comm)
    : dir_(dir)
    , comm_(comm)
  {}

  void
  BondVtkSeries::write(const dem::Simulation &sim)
  {
    const auto balls  = sim.gather_balls();
    const auto bonds  = sim.gather_bonds();
    const auto cracks = sim.gather_cracks();
    if (rank_of(comm_) != 0)
      return;
    std::unordered_map<std::int64_t, std::size_t> point; // ball id -> point index
    std::vector<dem::Vec2>                        points;
    for (const auto &b : balls)
      {
        point.emplace(b.id, points.size());
        points.push_back(b.x);
      }
    std::vector<std::pair<std::size_t, std::size_t>> lines;
    std::vector<double>                              fn, fs, m, intact;
    auto add = [&](std::int64_t a, std::int64_t b, double n, double s, double mo, double ok) {
      const auto pa = point.find(a), pb = point.find(b);
      if (pa == point.end() || pb == point.end())
        return;
      lines.emplace_back(pa->second, pb->second);
      fn.push_back(n);
      fs.push_back(s);
      m.push_back(mo);
      intact.push_back(ok);
    };
    for (const auto &b : bonds)
      add(b.a, b.b, b.fn, b.fs, b.m, 1);
    for (const auto &c : cracks)
      add(c.ball_a, c.ball_b, 0, 0, 0, 0);
    char name[64];
    std::snprintf(name, sizeof name, "bonds_%05zu.vtu", bonds_.size());
    write_line_vtu(dir_ / name,
                   points,
                   lines,
                   {{"normal_force", fn}, {"shear_force", fs}, {"moment", m}, {"intact", intact}});
    bonds_.emplace_back(sim.time(), name);
    write_pvd(dir_ / "bonds.pvd", bonds_);

    std::vector<dem::Vec2>                           ends;
    std::vector<std::pair<std::size_t, std::size_t>> segments;
    std::vector<double>                              mode, step, ball_a, ball_b;
    for (const auto &c : cracks)
      {
        const dem::Vec2 half = 0.5 * c.length * dem::Vec2(std::cos(c.angle), std::sin(c.angle));
        const dem::Vec2 x(c.x, c.y);
        segments.emplace_back(ends.size(), ends.size() + 1);
        ends.push_back(x - half);
        ends.push_back(x + half);
        mode.push_back(static_cast<double>(c.mode));
        step.push_back(static_cast<double>(c.step));
        ball_a.push_back(static_cast<double>(c.ball_a));
        ball_b.push_back(static_cast<double>(c.ball_b));
      }
    std::snprintf(name, sizeof name, "cracks_%05zu.vtu", cracks_.size());
    write_line_vtu(dir_ / name,
                   ends,
                   segments,
                   {{"mode", mode}, {"step", step}, {"ball_a", ball_a}, {"ball_b", ball_b}});
    cracks_.emplace_back(sim.time(), name);
    write_pvd(dir_ / "cracks.pvd", cracks_);
  }

  Progress::Progress(MPI_Comm comm, double interval_s)
    : active_(rank_of(comm) == 0 && interval_s > 0)
    , interval_(interval_s)
    , start_(std::chrono::steady_clock::now())
    , last_(start_)
  {}

  void
  Progress::update(const dem::Simulation &sim, double fraction, const char *phase)
  {
    if (!active_)
      return;
    const auto   now   = std::chrono::steady_clock::now();
    const double since = std::chrono::duration<double>(now - last_).count();
    if (since < interval_)
      return;
    // A scene may run several simulations one after another (the lab's genesis, then its
    // test): a step count below the last one is a new simulation's, counted from 0 and timed
    // from the last line (its time left then ignores the earlier one's).
    const bool new_run = sim.step() < last_step_;
    if (new_run)
      start_ = last_;
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    const double rate    = (new_run ? sim.step() : sim.step() - last_step_) / since;
    last_                = now;
    last_step_           = sim.step();
    char eta[48]         = "?";
    if (fraction > 0 && fraction <= 1)
      std::snprintf(eta, sizeof eta, "%.0f s", elapsed * (1 - fraction) / fraction);
    if (phase)
      std::printf("  %s:", phase);
    std::printf("  step %10llu  t = %-11.5g s  ratio %-9.3g  %8.0f steps/s  left %s\n",
                static_cast<unsigned long long>(sim.step()),
                sim.time(),
                sim.diagnostics().unbalanced_ratio,
                rate,
                eta);
    std::fflush(stdout);
  }

  double
  current_memory_bytes(MPI_Comm comm)
  {
    double        pages = 0, resident = 0;
    std::ifstream statm("/proc/self/statm");
    statm >> pages >> resident;
    double mine = resident * 4096.0, peak = mine;
    MPI_Allreduce(&mine, &peak, 1, MPI_DOUBLE, MPI_MAX, comm);
    return peak;
  }

  double
  peak_memory_bytes(MPI_Comm comm)
  {
    rusage u{};
    getrusage(RUSAGE_SELF, &u);
    double mine = static_cast<double>(u.ru_maxrss) * 1024.0, peak = mine;
    MPI_Allreduce(&mine, &peak, 1, MPI_DOUBLE, MPI_MAX, comm);
    return peak;
  }
} // namespace cairn
