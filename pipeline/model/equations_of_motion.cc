// The 6-DOF equations, written once on a generic scalar: double for the
// values, ceres::Jet for the exact derivatives (chunks of 12 variables). A
// bound CoefficientModel is evaluated on the values and, for Jets, its exact
// Jacobian carries the input tangents to the outputs. The state Jacobian the
// filters use is in closed form (equations_of_motion_jacobian.cc); the Jet
// form here is its independent reference.
#include "model/equations_of_motion.h"

#include <array>
#include <vector>

#include <ceres/jet.h>
#include <Eigen/Geometry>

#include "core/error.h"

namespace aeroid {
namespace {

constexpr int kChunk = 12;
using Jet = ceres::Jet<double, kChunk>;
constexpr int kMaxModelInputs = 256;
constexpr int kMaxModelOutputs = 1024;

template <typename T>
using Vec3 = Eigen::Matrix<T, 3, 1>;

double Value(double v) { return v; }
double Value(const Jet& v) { return v.a; }

// Evaluates the wanted outputs of a bound model (out[k] for b.outputs[k]).
template <typename T>
void EvaluateBound(const BoundModel& b, const FlightCondition<T>& fc, const T* u, T* out) {
  const int ni = b.model->num_inputs(), no = b.model->num_outputs();
  AEROID_CHECK(ni <= kMaxModelInputs && no <= kMaxModelOutputs);
  std::array<T, kMaxModelInputs> in_t;
  std::array<double, kMaxModelInputs> in;
  std::array<double, kMaxModelOutputs> all_out;
  for (int i = 0; i < ni; ++i) {
    const InputSource& s = b.sources[i];
    T v(s.offset);
    if (s.kind == InputSource::Kind::kFlightVariable) v = s.scale * fc.value[s.index] + s.offset;
    if (s.kind == InputSource::Kind::kAircraftInput) v = s.scale * u[s.index] + s.offset;
    in_t[i] = v;
    in[i] = Value(v);
  }
  if constexpr (std::is_same_v<T, double>) {
    b.model->Evaluate(in.data(), all_out.data());
    for (size_t k = 0; k < b.outputs.size(); ++k) out[k] = all_out[b.outputs[k]];
  } else {
    thread_local std::vector<double> jac;
    jac.resize(static_cast<size_t>(ni) * no);
    b.model->EvaluateWithJacobian(in.data(), all_out.data(), jac.data());
    for (size_t k = 0; k < b.outputs.size(); ++k) {
      const int o = b.outputs[k];
      out[k] = T(all_out[o]);
      for (int i = 0; i < ni; ++i) {
        const double d = jac[static_cast<size_t>(o) * ni + i];
        if (d != 0.0) out[k].v += d * in_t[i].v;
      }
    }
  }
}

// Six coefficients of `axes` turned into body-axis ones (body_from_stab =
// StabilityFromBody(alpha)^T, computed once for the baseline and increment).
template <typename T>
void ToBodyAxes(CoefficientAxes axes, const Eigen::Matrix<T, 3, 3>& body_from_stab, T* c) {
  if (axes == CoefficientAxes::kBody) return;
  const Vec3<T> f = body_from_stab * Vec3<T>(-c[0], c[1], -c[2]);
  const Vec3<T> m = body_from_stab * Vec3<T>(c[3], c[4], c[5]);
  for (int i = 0; i < 3; ++i) {
    c[i] = f[i];
    c[3 + i] = m[i];
  }
}

template <typename T>
struct Core {
  FlightCondition<T> fc;
  std::array<T, 6> coeff_body;
  Vec3<T> aero_f, aero_m, eng_f, eng_m, specific_force, omega_dot;
};

// xdot[12] and the by-products, from x[12], u[num_inputs], K_e, dc[6].
template <typename T>
void Derivative(const Aircraft& ac, const T* x, const T* u, const T& ke, const T* dc, T* xdot,
                Core<T>* c) {
  c->fc = AircraftFlightCondition(ac, x, u);
  const FlightCondition<T>& fc = c->fc;
  const T alpha = fc[FlightVariable::kAlpha];

  // Aerodynamics: baseline + increment + coefficient offsets, body axes.
  std::array<T, 6>& cb = c->coeff_body;
  const bool stability = ac.baseline_axes == CoefficientAxes::kStability ||
                         (ac.increment.bound() && ac.increment_axes == CoefficientAxes::kStability);
  const Eigen::Matrix<T, 3, 3> body_from_stab =
      stability ? Eigen::Matrix<T, 3, 3>(StabilityFromBody(alpha).transpose())
                : Eigen::Matrix<T, 3, 3>::Identity();
  if (ac.baseline.bound() && ac.baseline.model->IsIdenticallyZero()) {
    cb.fill(T(0.0));  // a null baseline: nothing to evaluate or turn
  } else {
    EvaluateBound(ac.baseline, fc, u, cb.data());
    ToBodyAxes(ac.baseline_axes, body_from_stab, cb.data());
  }
  if (ac.increment.bound()) {
    std::array<T, 6> ci;
    EvaluateBound(ac.increment, fc, u, ci.data());
    ToBodyAxes(ac.increment_axes, body_from_stab, ci.data());
    for (int i = 0; i < 6; ++i) cb[i] += ci[i];
  }
  for (int i = 0; i < 6; ++i) cb[i] += dc[i];
  const AircraftGeometry& g = ac.geometry;
  const T qs = fc[FlightVariable::kQbar] * g.wing_area_m2;
  c->aero_f = Vec3<T>(qs * cb[0], qs * cb[1], qs * cb[2]);
  c->aero_m = Vec3<T>(qs * g.span_m * cb[3], qs * g.chord_m * cb[4], qs * g.span_m * cb[5]) +
              g.aero_reference_rel_cg_m.cast<T>().cross(c->aero_f);

  // Engine, unscaled.
  c->eng_f.setZero();
  c->eng_m.setZero();
  if (ac.engine.kind == EngineModel::Kind::kModel) {
    std::array<T, 6> e;
    EvaluateBound(ac.engine.model, fc, u, e.data());
    c->eng_f = Vec3<T>(e[0], e[1], e[2]);
    c->eng_m =
        Vec3<T>(e[3], e[4], e[5]) + ac.engine.model_reference_rel_cg_m.cast<T>().cross(c->eng_f);
  } else if (ac.engine.kind == EngineModel::Kind::kMeasuredThrust) {
    c->eng_f = ac.engine.thrust_axis_body.cast<T>() * u[ac.engine.thrust_input];
    c->eng_m = ac.engine.thrust_point_rel_cg_m.cast<T>().cross(c->eng_f);
  }
  const Vec3<T> force = c->aero_f + ke * c->eng_f;
  const Vec3<T> moment = c->aero_m + ke * c->eng_m;

  // Rigid body.
  const Vec3<T> v(x[kStateU], x[kStateV], x[kStateW]);
  const Vec3<T> w(x[kStateP], x[kStateQ], x[kStateR]);
  const MassProperties& mp = ac.mass;
  c->specific_force = force / mp.mass_kg;
  // The attitude's sines and cosines once for gravity, Euler rates and the
  // position rate (the same values each helper computed for itself).
  using std::cos;
  using std::sin;
  using std::tan;
  const T sf = sin(x[kStatePhi]), cf = cos(x[kStatePhi]);
  const T st = sin(x[kStateTheta]), ct = cos(x[kStateTheta]);
  const Vec3<T> vdot =
      c->specific_force + GravityInBodyFromTrig(sf, cf, st, ct, ac.gravity_mps2) - w.cross(v);
  const Eigen::Matrix<T, 3, 3> inertia = mp.inertia_body.cast<T>();
  c->omega_dot = mp.inverse_inertia_body.cast<T>() * (moment - w.cross(inertia * w));
  const Vec3<T> euler_dot = EulerRatesFromTrig(sf, cf, tan(x[kStateTheta]), ct, w);
  const Vec3<T> pos_dot =
      BodyFromNedFromTrig(sf, cf, st, ct, sin(x[kStatePsi]), cos(x[kStatePsi])).transpose() * v;
  for (int i = 0; i < 3; ++i) {
    xdot[kStateU + i] = vdot[i];
    xdot[kStateP + i] = c->omega_dot[i];
    xdot[kStatePhi + i] = euler_dot[i];
    xdot[kStateNorth + i] = pos_dot[i];
  }
}

void FillOutputs(const Core<double>& c, DynamicsOutputs* out) {
  out->flight_condition = c.fc;
  out->specific_force_body = c.specific_force;
  out->omega_dot_body = c.omega_dot;
  out->aero_force_body = c.aero_f;
  out->aero_moment_body = c.aero_m;
  out->engine_force_body = c.eng_f;
  out->engine_moment_body = c.eng_m;
  for (int i = 0; i < 6; ++i) out->aero_coefficients_body[i] = c.coeff_body[i];
}

}  // namespace

StateVector StateDerivative(const Aircraft& aircraft, const StateVector& x, const InputVector& u,
                            DynamicsOutputs* outputs) {
  AEROID_CHECK(u.size() == aircraft.num_inputs());
  StateVector xdot;
  Core<double> c;
  const double dc[6] = {0, 0, 0, 0, 0, 0};
  Derivative<double>(aircraft, x.data(), u.data(), aircraft.engine_scale, dc, xdot.data(), &c);
  if (outputs) FillOutputs(c, outputs);
  return xdot;
}

StateVector StateDerivativeWithJacobian(const Aircraft& aircraft, const StateVector& x,
                                        const InputVector& u, DynamicsJacobian* jacobian,
                                        DynamicsOutputs* outputs) {
  AEROID_CHECK(u.size() == aircraft.num_inputs());
  const int nu = aircraft.num_inputs();
  const int nz = kStateSize + nu + 7;
  // All variables in one vector: x, u, K_e, dc.
  std::vector<double> z(nz, 0.0);
  for (int i = 0; i < kStateSize; ++i) z[i] = x[i];
  for (int i = 0; i < nu; ++i) z[kStateSize + i] = u[i];
  z[kStateSize + nu] = aircraft.engine_scale;
  jacobian->num_inputs = nu;
  jacobian->matrix.resize(DynamicsJacobian::kRows, nz);
  std::vector<Jet> zj(nz);
  Core<Jet> c;
  std::array<Jet, kStateSize> xdot;
  for (int start = 0; start < nz; start += kChunk) {
    for (int i = 0; i < nz; ++i) {
      zj[i] = Jet(z[i]);
      if (i >= start && i < start + kChunk) zj[i].v[i - start] = 1.0;
    }
    Derivative<Jet>(aircraft, zj.data(), zj.data() + kStateSize, zj[kStateSize + nu],
                    zj.data() + kStateSize + nu + 1, xdot.data(), &c);
    const int width = std::min(kChunk, nz - start);
    for (int r = 0; r < kStateSize; ++r)
      jacobian->matrix.block(r, start, 1, width) = xdot[r].v.head(width).transpose();
    for (int r = 0; r < 3; ++r)
      jacobian->matrix.block(kStateSize + r, start, 1, width) =
          c.specific_force[r].v.head(width).transpose();
  }
  StateVector value;
  for (int i = 0; i < kStateSize; ++i) value[i] = xdot[i].a;
  if (outputs) {
    Core<double> cd;
    const double dc[6] = {0, 0, 0, 0, 0, 0};
    StateVector again;
    Derivative<double>(aircraft, x.data(), u.data(), aircraft.engine_scale, dc, again.data(), &cd);
    FillOutputs(cd, outputs);
  }
  return value;
}

}  // namespace aeroid
