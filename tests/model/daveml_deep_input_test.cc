// DAVE-ML inputs found while fuzzing the reader (fuzz/README.md) that are
// legal but extreme: each once crashed `aeroid model check` and must now
// compile and evaluate, or be an InputError naming the file.
#include <gtest/gtest.h>

#include <string>

#include "core/error.h"
#include "model/daveml_model.h"

namespace aeroid {
namespace {

// y = v[n-1] + 1, v[i] = v[i-1] + 1, v[0] = x the input; each variable is
// defined before the one it uses, so ordering them follows the whole chain.
std::string ReversedChain(int n) {
  std::string xml = "<DAVEfunc>\n";
  xml += "<variableDef name=\"y\" varID=\"y\" units=\"nd\"><calculation><math><apply><plus/><ci>v" +
         std::to_string(n - 1) + "</ci><cn>1</cn></apply></math></calculation><isOutput/>"
         "</variableDef>\n";
  for (int i = n - 1; i > 0; --i)
    xml += "<variableDef name=\"n" + std::to_string(i) + "\" varID=\"v" + std::to_string(i) +
           "\" units=\"nd\"><calculation><math><apply><plus/><ci>v" + std::to_string(i - 1) +
           "</ci><cn>1</cn></apply></math></calculation></variableDef>\n";
  xml += "<variableDef name=\"x\" varID=\"v0\" units=\"nd\"><isInput/></variableDef>\n</DAVEfunc>\n";
  return xml;
}

TEST(DaveMlDeepInput, ALongChainOfDependenciesCompilesWithoutOverflowingTheStack) {
  // 20,000 variables (3 MB): the recursive ordering overflowed an 8 MB stack
  // (SIGSEGV in aeroid model check).
  const DaveMlModel m = ParseDaveMl(ReversedChain(20000), "chain.dml");
  ASSERT_EQ(m.num_inputs(), 1);
  ASSERT_EQ(m.num_outputs(), 1);
  const double x = 0.5;
  double y = 0.0, dydx = 0.0;
  m.EvaluateWithJacobian(&x, &y, &dydx);
  EXPECT_EQ(y, 0.5 + 20000.0);
  EXPECT_EQ(dydx, 1.0);
}

TEST(DaveMlDeepInput, ACycleAtTheEndOfALongChainIsNamedWithItsMembers) {
  // v0 is made to use y: y -> v19999 -> ... -> v0 -> y.
  std::string xml = ReversedChain(20000);
  const std::string input = "<variableDef name=\"x\" varID=\"v0\" units=\"nd\"><isInput/></variableDef>";
  xml.replace(xml.find(input), input.size(),
              "<variableDef name=\"x\" varID=\"v0\" units=\"nd\"><calculation><math><apply><plus/>"
              "<ci>y</ci><cn>1</cn></apply></math></calculation></variableDef>");
  try {
    (void)ParseDaveMl(xml, "cycle.dml");
    FAIL() << "no InputError";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("cycle.dml:2"), std::string::npos) << what.substr(0, 200);
    EXPECT_NE(what.find("cyclic dependency: y -> v19999 -> v19998"), std::string::npos)
        << what.substr(0, 200);
    EXPECT_NE(what.find("v1 -> v0 -> y"), std::string::npos);
  }
}

}  // namespace
}  // namespace aeroid
