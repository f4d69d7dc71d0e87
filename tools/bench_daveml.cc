// Benchmark of the compiled DAVE-ML evaluator on NASA's F-16 models: ns per
// aero evaluation, per aero + propulsion evaluation, and per evaluation with
// the exact Jacobian (aero: 9 outputs x 9 inputs; prop: 6 x 3). Inputs cycle
// through 1024 random flight conditions so searches do not always hit the
// same interval.
//   bench_daveml [DAVEML_DIR]   (default: the configured shared data folder)
#include <time.h>

#include <algorithm>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/units.h"
#include "model/daveml_model.h"

namespace {

double ThreadCpuNanoseconds() {
  timespec t;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return t.tv_sec * 1e9 + t.tv_nsec;
}

// Best of 5 runs, in thread CPU time (the machine is shared; wall time counts
// the other processes' turns too).
template <typename F>
double NanosecondsPerCall(int calls, F&& f) {
  for (int i = 0; i < calls / 10; ++i) f(i);  // warm up
  double best = 1e300;
  for (int repeat = 0; repeat < 5; ++repeat) {
    const double start = ThreadCpuNanoseconds();
    for (int i = 0; i < calls; ++i) f(i);
    best = std::min(best, (ThreadCpuNanoseconds() - start) / calls);
  }
  return best;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string dir = argc > 1 ? argv[1] : std::string(AEROID_SHARED_DIR) + "/data/daveml";
  try {
    const aeroid::DaveMlModel aero = aeroid::LoadDaveMl(dir + "/F16_aero.dml");
    const aeroid::DaveMlModel prop = aeroid::LoadDaveMl(dir + "/F16_prop.dml");
    constexpr int kPoints = 1024;
    std::mt19937 rng(1);
    auto u = [&](double lo, double hi) {
      return std::uniform_real_distribution<double>(lo, hi)(rng);
    };
    std::vector<double> aero_in(kPoints * 9), prop_in(kPoints * 3);
    for (int p = 0; p < kPoints; ++p) {
      double* a = &aero_in[p * 9];
      a[aero.InputIndex("vt")] = u(80, 250);
      a[aero.InputIndex("alpha")] = u(-10, 45) * aeroid::kDegToRad;
      a[aero.InputIndex("beta")] = u(-20, 20) * aeroid::kDegToRad;
      for (const char* rate : {"p", "q", "r"}) a[aero.InputIndex(rate)] = u(-1, 1);
      for (const char* surface : {"el", "ail", "rdr"})
        a[aero.InputIndex(surface)] = u(-20, 20) * aeroid::kDegToRad;
      double* t = &prop_in[p * 3];
      t[prop.InputIndex("powerLeverAngle")] = u(0, 1);
      t[prop.InputIndex("altitudeMSL")] = u(0, 15000);
      t[prop.InputIndex("mach")] = u(0, 0.9);
    }
    std::vector<double> aero_out(aero.num_outputs()), prop_out(prop.num_outputs());
    std::vector<double> aero_jac(aero.num_outputs() * 9), prop_jac(prop.num_outputs() * 3);
    double sink = 0.0;
    const int calls = 2'000'000;
    const double t_aero = NanosecondsPerCall(calls, [&](int i) {
      aero.Evaluate(&aero_in[(i % kPoints) * 9], aero_out.data());
      sink += aero_out[0];
    });
    const double t_both = NanosecondsPerCall(calls, [&](int i) {
      aero.Evaluate(&aero_in[(i % kPoints) * 9], aero_out.data());
      prop.Evaluate(&prop_in[(i % kPoints) * 3], prop_out.data());
      sink += aero_out[0] + prop_out[0];
    });
    const double t_aero_jac = NanosecondsPerCall(calls / 4, [&](int i) {
      aero.EvaluateWithJacobian(&aero_in[(i % kPoints) * 9], aero_out.data(), aero_jac.data());
      sink += aero_jac[1];
    });
    const double t_both_jac = NanosecondsPerCall(calls / 4, [&](int i) {
      aero.EvaluateWithJacobian(&aero_in[(i % kPoints) * 9], aero_out.data(), aero_jac.data());
      prop.EvaluateWithJacobian(&prop_in[(i % kPoints) * 3], prop_out.data(), prop_jac.data());
      sink += aero_jac[1] + prop_jac[0];
    });
    std::printf("F-16 aero plan: %zu instructions, %zu searches, %zu tables, %d registers\n",
                aero.plan().instructions.size(), aero.plan().searches.size(),
                aero.plan().tables.size(), aero.plan().num_registers());
    std::printf("F-16 prop plan: %zu instructions, %zu searches, %zu tables, %d registers\n",
                prop.plan().instructions.size(), prop.plan().searches.size(),
                prop.plan().tables.size(), prop.plan().num_registers());
    std::printf("aero Evaluate:                    %7.1f ns\n", t_aero);
    std::printf("aero + prop Evaluate:             %7.1f ns\n", t_both);
    std::printf("aero EvaluateWithJacobian (9x9):  %7.1f ns\n", t_aero_jac);
    std::printf("aero + prop with Jacobians:       %7.1f ns\n", t_both_jac);
    std::printf("(checksum %.6g)\n", sink);
  } catch (const aeroid::InputError& e) {
    std::fprintf(stderr, "bench_daveml: %s\n", e.what());
    return 3;
  }
  return 0;
}
