#pragma once

#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/patterns.h>

#include <functional>
#include <memory>
#include <string>
#include <type_traits>
#include <vector>

namespace cairn
{
  /**
   * @brief The entries of one subsection, each written once: its name, default text, pattern
   * and documentation beside the variable it is read into.
   *
   * A block is a list built by one function (for instance specimen_block() in
   * dem_parameters.h); declare() declares its entries and parse() reads them into their
   * variables, so the name a parameter is declared under and the name it is read by cannot
   * drift apart. Checks that need several entries run after parse(), in the code that owns
   * the variables.
   *
   * deal.II's ParameterAcceptor binds variables the same way, but it prints a default from
   * the variable's value (0.27e-3 becomes 0.00027) and keeps one global list for the program;
   * here the default is the text the user reads and each scene has its own ParameterHandler.
   */
  class ParameterBlock
  {
  public:
    /// Entries of the subsection `path`, its levels joined by '/' ("Contact/Viscoelastic").
    explicit ParameterBlock(const std::string &path);

    ParameterBlock &
    add(const std::string                   &name,
        double                              &variable,
        const std::string                   &default_text,
        const dealii::Patterns::PatternBase &pattern,
        const std::string                   &doc);
    ParameterBlock &
    add(const std::string                   &name,
        bool                                &variable,
        const std::string                   &default_text,
        const dealii::Patterns::PatternBase &pattern,
        const std::string                   &doc);
    ParameterBlock &
    add(const std::string                   &name,
        std::string                         &variable,
        const std::string                   &default_text,
        const dealii::Patterns::PatternBase &pattern,
        const std::string                   &doc);
    template <typename Int,
              std::enable_if_t<std::is_integral_v<Int> && !std::is_same_v<Int, bool>, int> = 0>
    ParameterBlock &
    add(const std::string                   &name,
        Int                                 &variable,
        const std::string                   &default_text,
        const dealii::Patterns::PatternBase &pattern,
        const std::string                   &doc)
    {
      return add_read(name,
                      default_text,
                      pattern,
                      doc,
                      [&variable](dealii::ParameterHandler &prm, const std::string &n) {
                        variable = static_cast<Int>(prm.get_integer(n));
                      });
    }
    /// A selection read as a flag: `variable` is true when the text is `true_text`.
    ParameterBlock &
    add_flag(const std::string                   &name,
             bool                                &variable,
             const std::string                   &default_text,
             const dealii::Patterns::PatternBase &pattern,
             const std::string                   &doc,
             const std::string                   &true_text);
    /// An entry read by `read(text)` (a value that sets several variables).
    ParameterBlock &
    add_text(const std::string                       &name,
             const std::string                       &default_text,
             const dealii::Patterns::PatternBase     &pattern,
             const std::string                       &doc,
             std::function<void(const std::string &)> read);

    /// Runs `finish` at the end of parse(), in the order added (values derived from several
    /// entries).
    ParameterBlock &
    after_parse(std::function<void()> finish);

    /// Leaves out the entry `name`, for a scene that has only part of a shared block: the
    /// entry is neither declared nor read, its variable keeps the value it had.
    ParameterBlock &
    without(const std::string &name);

    void
    declare(dealii::ParameterHandler &prm) const;
    void
    parse(dealii::ParameterHandler &prm) const;

  private:
    using Reader = std::function<void(dealii::ParameterHandler &, const std::string &)>;
    ParameterBlock &
    add_read(const std::string                   &name,
             const std::string                   &default_text,
             const dealii::Patterns::PatternBase &pattern,
             const std::string                   &doc,
             Reader                               read);
    struct Entry
    {
      std::string                                    name, default_text, doc;
      std::shared_ptr<dealii::Patterns::PatternBase> pattern;
      Reader                                         read;
    };
    void
    enter(dealii::ParameterHandler &prm) const;
    void
    leave(dealii::ParameterHandler &prm) const;

    std::vector<std::string>           path_;
    std::vector<Entry>                 entries_;
    std::vector<std::function<void()>> finish_;
  };
} // namespace cairn
