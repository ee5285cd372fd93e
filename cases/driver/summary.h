#pragma once

#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace cairn
{
  /**
   * @brief Ordered key/value record of a run, written as `summary.json`.
   *
   * Scenes put their key results here (`set("contact_duration_s", t)`); the driver adds the scene
   * name, every parameter value, wall time, rank count, compiler and git revision. Keys keep their
   * insertion order; setting a key twice replaces its value.
   */
  class Summary
  {
  public:
    void
    set(const std::string &key, double value);
    void
    set(const std::string &key, bool value);
    void
    set(const std::string &key, const std::string &value);
    void
    set(const std::string &key, const char *value)
    {
      set(key, std::string(value));
    }
    template <typename Int>
    std::enable_if_t<std::is_integral_v<Int> && !std::is_same_v<Int, bool>>
    set(const std::string &key, Int value)
    {
      set_raw(key, std::to_string(value));
    }
    /// A value that is already valid JSON text (an object or an array).
    void
    set_raw(const std::string &key, const std::string &json);
    void
    set(const std::string &key, const std::vector<double> &values);

    std::string
    to_json() const;

    /// Writes to_json() to `path` through a temporary file and a rename.
    void
    write(const std::string &path) const;

  private:
    std::vector<std::pair<std::string, std::string>> entries_;
  };

  /// JSON string literal of `s` (quotes and escapes).
  std::string
  json_quote(const std::string &s);
  /// JSON number: shortest round-trip decimal; NaN and infinities become null.
  std::string
  json_number(double v);
} // namespace cairn
