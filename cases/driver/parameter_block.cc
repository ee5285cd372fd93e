#include "parameter_block.h"

#include <algorithm>
#include <stdexcept>

namespace cairn
{
  ParameterBlock::ParameterBlock(const std::string &path)
  {
    std::size_t start = 0;
    while (true)
      {
        const auto slash = path.find('/', start);
        path_.push_back(path.substr(start, slash - start));
        if (slash == std::string::npos)
          break;
        start = slash + 1;
      }
  }

  ParameterBlock &
  ParameterBlock::add_read(const std::string                   &name,
                           const std::string                   &default_text,
                           const dealii::Patterns::PatternBase &pattern,
                           const std::string                   &doc,
                           Reader                               read)
  {
    entries_.push_back({name, default_text, doc, pattern.clone(), std::move(read)});
    return *this;
  }

  ParameterBlock &
  ParameterBlock::add(const std::string                   &name,
                      double                              &variable,
                      const std::string                   &default_text,
                      const dealii::Patterns::PatternBase &pattern,
                      const std::string                   &doc)
  {
    return add_read(name,
                    default_text,
                    pattern,
                    doc,
                    [&variable](dealii::ParameterHandler &prm, const std::string &n) {
                      variable = prm.get_double(n);
                    });
  }

  ParameterBlock &
  ParameterBlock::add(const std::string                   &name,
                      bool                                &variable,
                      const std::string                   &default_text,
                      const dealii::Patterns::PatternBase &pattern,
                      const std::string                   &doc)
  {
    return add_read(name,
                    default_text,
                    pattern,
                    doc,
                    [&variable](dealii::ParameterHandler &prm, const std::string &n) {
                      variable = prm.get_bool(n);
                    });
  }

  ParameterBlock &
  ParameterBlock::add(const std::string                   &name,
                      std::string                         &variable,
                      const std::string                   &default_text,
                      const dealii::Patterns::PatternBase &pattern,
                      const std::string                   &doc)
  {
    return add_read(name,
                    default_text,
                    pattern,
                    doc,
                    [&variable](dealii::ParameterHandler &prm, const std::string &n) {
                      variable = prm.get(n);
                    });
  }

  ParameterBlock &
  ParameterBlock::add_flag(const std::string                   &name,
                           bool                                &variable,
                           const std::string                   &default_text,
                           const dealii::Patterns::PatternBase &pattern,
                           const std::string                   &doc,
                           const std::string                   &true_text)
  {
    return add_read(name,
                    default_text,
                    pattern,
                    doc,
                    [&variable, true_text](dealii::ParameterHandler &prm, const std::string &n) {
                      variable = prm.get(n) == true_text;
                    });
  }

  ParameterBlock &
  ParameterBlock::add_text(const std::string                       &name,
                           const std::string                       &default_text,
                           const dealii::Patterns::PatternBase     &pattern,
                           const std::string                       &doc,
                           std::function<void(const std::string &)> read)
  {
    return add_read(name,
                    default_text,
                    pattern,
                    doc,
                    [read = std::move(read)](dealii::ParameterHandler &prm, const std::string &n) {
                      read(prm.get(n));
                    });
  }

  ParameterBlock &
  ParameterBlock::after_parse(std::function<void()> finish)
  {
    finish_.push_back(std::move(finish));
    return *this;
  }

  ParameterBlock &
  ParameterBlock::without(const std::string &name)
  {
    const auto it = std::find_if(entries_.begin(), entries_.end(), [&name](const Entry &e) {
      return e.name == name;
    });
    if (it == entries_.end())
      throw std::logic_error("ParameterBlock::without: no entry \"" + name + "\"");
    entries_.erase(it);
    return *this;
  }

  void
  ParameterBlock::enter(dealii::ParameterHandler &prm) const
  {
    for (const auto &level : path_)
      prm.enter_subsection(level);
  }

  void
  ParameterBlock::leave(dealii::ParameterHandler &prm) const
  {
    for (std::size_t k = 0; k < path_.size(); ++k)
      prm.leave_subsection();
  }

  void
  ParameterBlock::declare(dealii::ParameterHandler &prm) const
  {
    enter(prm);
    for (const auto &e : entries_)
      prm.declare_entry(e.name, e.default_text, *e.pattern, e.doc);
    leave(prm);
  }

  void
  ParameterBlock::parse(dealii::ParameterHandler &prm) const
  {
    enter(prm);
    try
      {
        for (const auto &e : entries_)
          e.read(prm, e.name);
      }
    catch (...)
      {
        leave(prm);
        throw;
      }
    leave(prm);
    for (const auto &f : finish_)
      f();
  }
} // namespace cairn
