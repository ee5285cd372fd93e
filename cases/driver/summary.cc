#include "summary.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <stdexcept>

namespace cairn
{
  std::string
  json_quote(const std::string &s)
  {
    std::string out = "\"";
    for (const char c : s)
      switch (c)
        {
          case '"':
            out += "\\\"";
            break;
          case '\\':
            out += "\\\\";
            break;
          case '\n':
            out += "\\n";
            break;
          case '\t':
            out += "\\t";
            break;
          case '\r':
            out += "\\r";
            break;
          default:
            if (static_cast<unsigned char>(c) < 0x20)
              {
                char buf[8];
                std::snprintf(buf, sizeof buf, "\\u%04x", c);
                out += buf;
              }
            else
              out += c;
        }
    return out + "\"";
  }

  std::string
  json_number(const double v)
  {
    if (!std::isfinite(v))
      return "null";
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.17g", v);
    // Prefer the shortest representation that reads back to the same double.
    for (int p = 1; p < 17; ++p)
      {
        char s[32];
        std::snprintf(s, sizeof s, "%.*g", p, v);
        if (std::strtod(s, nullptr) == v)
          return s;
      }
    return buf;
  }

  void
  Summary::set_raw(const std::string &key, const std::string &json)
  {
    for (auto &e : entries_)
      if (e.first == key)
        {
          e.second = json;
          return;
        }
    entries_.emplace_back(key, json);
  }

  void
  Summary::set(const std::string &key, const double value)
  {
    set_raw(key, json_number(value));
  }

  void
  Summary::set(const std::string &key, const bool value)
  {
    set_raw(key, value ? "true" : "false");
  }

  void
  Summary::set(const std::string &key, const std::string &value)
  {
    set_raw(key, json_quote(value));
  }

  void
  Summary::set(const std::string &key, const std::vector<double> &values)
  {
    std::string s = "[";
    for (std::size_t i = 0; i < values.size(); ++i)
      s += (i ? ", " : "") + json_number(values[i]);
    set_raw(key, s + "]");
  }

  std::string
  Summary::to_json() const
  {
    std::string out = "{\n";
    for (std::size_t i = 0; i < entries_.size(); ++i)
      out += "  " + json_quote(entries_[i].first) + ": " + entries_[i].second +
             (i + 1 < entries_.size() ? ",\n" : "\n");
    return out + "}\n";
  }

  void
  Summary::write(const std::string &path) const
  {
    const std::string tmp = path + ".tmp";
    {
      std::ofstream f(tmp);
      f << to_json();
      f.close(); // flushes: a full disk shows here, not silently at destruction
      if (!f)
        throw std::runtime_error("output: cannot write " + tmp);
    }
    if (std::rename(tmp.c_str(), path.c_str()) != 0)
      throw std::runtime_error("cannot rename " + tmp + " to " + path);
  }
} // namespace cairn
