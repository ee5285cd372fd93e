// ParameterBlock (cases/driver/parameter_block.h): an entry is declared with the default text
// as written, and parse() reads the values set into the variables it was bound to. The
// references are the texts and values written in each test (exact: "2.5", "1e-6" and the
// integers are read without rounding, and a default is kept as text).
#include <deal.II/base/parameter_handler.h>

#include <gtest/gtest.h>

#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "cases/driver/parameter_block.h"

namespace
{
  using cairn::ParameterBlock;
  using dealii::Patterns::Bool;
  using dealii::Patterns::Double;
  using dealii::Patterns::Integer;
  using dealii::Patterns::Selection;

  struct Values
  {
    double        x    = 0;
    long          n    = 0;
    unsigned int  u    = 0;
    std::uint64_t seed = 0;
    bool          b = false, flag = false;
    std::string   text;
    double        from_text = 0;
  };

  ParameterBlock
  block(Values &v)
  {
    ParameterBlock b("Outer/Inner");
    b.add("x", v.x, "0.27e-3", Double(), "a double");
    b.add("n", v.n, "-3", Integer(), "a long");
    b.add("u", v.u, "4", Integer(0), "an unsigned");
    b.add("seed", v.seed, "11", Integer(0), "");
    b.add("b", v.b, "false", Bool(), "a bool");
    b.add_flag("mode", v.flag, "remove", Selection("remove|keep"), "a flag", "keep");
    b.add("text", v.text, "", dealii::Patterns::Anything(), "a string");
    b.add_text("pair",
               "1, 2",
               dealii::Patterns::Anything(),
               "read by a function",
               [&v](const std::string &t) { v.from_text = t.size(); });
    return b;
  }
} // namespace

TEST(ParameterBlock, DeclaresTheDefaultTextInItsSubsection)
{
  dealii::ParameterHandler prm;
  Values                   v;
  block(v).declare(prm);
  prm.enter_subsection("Outer");
  prm.enter_subsection("Inner");
  EXPECT_EQ(prm.get("x"), "0.27e-3"); // as written, not reformatted from a double
  EXPECT_EQ(prm.get("n"), "-3");
  EXPECT_EQ(prm.get("mode"), "remove");
  EXPECT_EQ(prm.get("pair"), "1, 2");
  prm.leave_subsection();
  prm.leave_subsection();
}

TEST(ParameterBlock, ParsesIntoTheBoundVariables)
{
  dealii::ParameterHandler prm;
  Values                   v;
  block(v).declare(prm);
  prm.enter_subsection("Outer");
  prm.enter_subsection("Inner");
  prm.set("x", "2.5");
  prm.set("n", "-7");
  prm.set("u", "9");
  prm.set("b", "true");
  prm.set("mode", "keep");
  prm.set("text", "some words");
  prm.set("pair", "abc");
  prm.leave_subsection();
  prm.leave_subsection();
  block(v).parse(prm);
  EXPECT_EQ(v.x, 2.5);
  EXPECT_EQ(v.n, -7);
  EXPECT_EQ(v.u, 9u);
  EXPECT_EQ(v.seed, 11u); // the default
  EXPECT_TRUE(v.b);
  EXPECT_TRUE(v.flag);
  EXPECT_EQ(v.text, "some words");
  EXPECT_EQ(v.from_text, 3); // the reader saw "abc"
}

TEST(ParameterBlock, AfterParseRunsOnceTheEntriesAreRead)
{
  dealii::ParameterHandler prm;
  double                   a = 0, b = 0;
  std::vector<double>      seen;
  auto                     make = [&] {
    ParameterBlock s("S");
    s.add("a", a, "1e-6", Double(), "");
    s.after_parse([&] { seen.push_back(a + b); });
    s.add("b", b, "2", Double(), "");
    s.after_parse([&] { seen.push_back(10 * b); });
    return s;
  };
  make().declare(prm);
  make().parse(prm);
  ASSERT_EQ(seen.size(), 2u);
  EXPECT_EQ(seen[0], 1e-6 + 2); // both entries read before the first hook
  EXPECT_EQ(seen[1], 20);
}

TEST(ParameterBlock, LeavesItsSubsectionWhenAReaderThrows)
{
  dealii::ParameterHandler prm;
  prm.declare_entry("top", "1", Double(), "");
  ParameterBlock throwing("A/B");
  throwing.add_text("t", "x", dealii::Patterns::Anything(), "", [](const std::string &) {
    throw std::runtime_error("bad");
  });
  throwing.declare(prm);
  EXPECT_THROW(throwing.parse(prm), std::runtime_error);
  EXPECT_EQ(prm.get("top"), "1"); // back at the top level
}

TEST(ParameterBlock, WithoutLeavesAnEntryOut)
{
  dealii::ParameterHandler prm;
  Values                   v;
  v.x              = 7; // what the variable held before
  ParameterBlock b = block(v);
  b.without("x");
  b.declare(prm);
  std::ostringstream printed;
  prm.print_parameters(printed, dealii::ParameterHandler::ShortPRM);
  EXPECT_EQ(printed.str().find("set x "), std::string::npos) << printed.str(); // not declared
  EXPECT_NE(printed.str().find("set n "), std::string::npos) << printed.str(); // the others are
  b.parse(prm);
  EXPECT_EQ(v.x, 7); // not read: kept
  EXPECT_EQ(v.n, -3);
  EXPECT_THROW(b.without("no such entry"), std::logic_error);
}
