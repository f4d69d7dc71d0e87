// Benchmark of the flight-dynamics core on NASA's F-16 (workflows/aircraft/
// f16.toml): one aero + propulsion evaluation, one state derivative, one
// Euler and one RK4 6-DOF step, and the exact Jacobian of the derivative.
//   bench_dynamics [aircraft.toml]   (default: the source tree's f16.toml)
// Prints ns of thread CPU time per call (median of 7 batches) and steps per
// second on one core. Figures are
// recorded in BENCHMARKS.md.
#include <algorithm>
#include <cstdio>
#include <ctime>
#include <string>
#include <vector>

#include "core/error.h"
#include "model/aircraft_config.h"
#include "model/equations_of_motion.h"
#include "model/integrator.h"
#include "model/trim.h"

namespace {

// Thread CPU time, so that other processes on a shared machine do not count.
double ThreadCpuNs() {
  timespec t;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return 1e9 * static_cast<double>(t.tv_sec) + static_cast<double>(t.tv_nsec);
}

// Median over 7 batches of ns per call of f.
template <typename F>
double NsPerCall(int calls, F&& f) {
  std::vector<double> batches;
  for (int b = 0; b < 7; ++b) {
    const double t0 = ThreadCpuNs();
    for (int i = 0; i < calls; ++i) f(i);
    batches.push_back((ThreadCpuNs() - t0) / calls);
  }
  std::sort(batches.begin(), batches.end());
  return batches[3];
}

}  // namespace

int main(int argc, char** argv) {
  using namespace aeroid;
  const std::string path =
      argc > 1 ? argv[1] : std::string(AEROID_SOURCE_DIR) + "/workflows/aircraft/f16.toml";
  Aircraft f16;
  try {
    f16 = LoadAircraftConfig(path);
  } catch (const InputError& e) {
    std::fprintf(stderr, "bench_dynamics: %s\n", e.what());
    return 3;
  }
  TrimOptions o;
  o.altitude_m = 3000.0;
  o.airspeed_mps = 150.0;
  const TrimResult trim = Trim(f16, o);
  if (!trim.converged) {
    std::fprintf(stderr, "bench_dynamics: trim failed\n");
    return 1;
  }
  const StateVector x0 = trim.state.ToVector();
  const InputVector u0 = trim.inputs;
  volatile double sink = 0.0;

  // Aero + propulsion: the two DAVE-ML models at the trim inputs.
  const CoefficientModel& aero = *f16.baseline.model;
  const CoefficientModel& prop = *f16.engine.model.model;
  std::vector<double> ain(aero.num_inputs()), aout(aero.num_outputs());
  std::vector<double> pin(prop.num_inputs()), pout(prop.num_outputs());
  const FlightCondition<double>& fc = trim.outputs.flight_condition;
  auto fill = [&](const BoundModel& b, std::vector<double>* in) {
    for (size_t i = 0; i < in->size(); ++i) {
      const InputSource& s = b.sources[i];
      double v = s.offset;
      if (s.kind == InputSource::Kind::kFlightVariable) v += s.scale * fc.value[s.index];
      if (s.kind == InputSource::Kind::kAircraftInput) v += s.scale * u0[s.index];
      (*in)[i] = v;
    }
  };
  fill(f16.baseline, &ain);
  fill(f16.engine.model, &pin);
  const double ns_models = NsPerCall(200000, [&](int i) {
    ain[1] = trim.alpha + 1e-9 * (i & 7);
    aero.Evaluate(ain.data(), aout.data());
    prop.Evaluate(pin.data(), pout.data());
    sink = sink + aout[0] + pout[0];
  });
  const double ns_derivative = NsPerCall(200000, [&](int i) {
    StateVector x = x0;
    x[kStateQ] += 1e-9 * (i & 7);
    sink = sink + StateDerivative(f16, x, u0)[kStateU];
  });
  StateVector x = x0;
  const double ns_euler = NsPerCall(200000, [&](int) {
    x = EulerStep(f16, x, u0, 1e-6);  // tiny dt: stays near trim over the run
    sink = sink + x[0];
  });
  x = x0;
  const double ns_rk4 = NsPerCall(50000, [&](int) {
    x = Rk4Step(f16, x, u0, u0, 1e-6);
    sink = sink + x[0];
  });
  DynamicsJacobian jac;
  const double ns_jacobian = NsPerCall(20000, [&](int i) {
    StateVector xx = x0;
    xx[kStateQ] += 1e-9 * (i & 7);
    sink = sink + StateDerivativeWithJacobian(f16, xx, u0, &jac)[0] + jac.matrix(0, 0);
  });
  std::printf("bench_dynamics: %s, trimmed at 3000 m, 150 m/s (one core)\n", f16.name.c_str());
  std::printf("  F-16 aero + propulsion evaluation  %8.1f ns\n", ns_models);
  std::printf("  state derivative (6-DOF + models)  %8.1f ns\n", ns_derivative);
  std::printf("  Euler 6-DOF step                   %8.1f ns  (%.2f M steps/s/core)\n", ns_euler,
              1e3 / ns_euler);
  std::printf("  RK4 6-DOF step                     %8.1f ns  (%.2f M steps/s/core)\n", ns_rk4,
              1e3 / ns_rk4);
  std::printf("  derivative + exact Jacobian        %8.1f ns  (15 x %d)\n", ns_jacobian,
              static_cast<int>(jac.matrix.cols()));
  return sink == 12345.6789 ? 1 : 0;
}
