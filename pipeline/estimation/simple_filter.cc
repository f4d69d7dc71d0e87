// The simple filter's loop: state and sensitivities per sample, no heap
// allocation inside the loop (buffers are sized once per maneuver).
#include "estimation/simple_filter.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <utility>

#include "core/error.h"
#include "estimation/increment_binding.h"
#include "estimation/increment_point.h"
#include "estimation/rk4_transition.h"
#include "estimation/sensitivity_product.h"
#include "model/equations_of_motion.h"
#include "model/frames.h"
#include "model/increment_forces.h"

namespace aeroid {
namespace {

// Sensitivities d x / d theta, row-major: the products below combine whole
// rows, skipping the many exact zeros of the equations' and the outputs'
// Jacobians (nothing depends on north and east; a rate or attitude output
// reads one state).
using Sens = Sensitivities;
using internal::SparseTimes;

// RK4's sensitivities go by the step's transition (rk4_transition.h) from
// this many columns on, for nd directions: per step the stagewise form
// multiplies S (nc columns) four times, the transition runs the stages on
// at most 10 + 4 nd columns (three products on up to 10 + 3 nd) and
// multiplies S once. On the HFB-320 case (11 columns, nd = 3) the
// transition costs more instructions, on bench_estimate's 90 columns
// (nd = 6) far fewer (BENCHMARKS.md, bench_estimate).
int TransitionMinColumns(int nd) { return 2 * (Rk4Transition::kMaxLive + 2 * nd); }

// The RK4 sensitivities' sums over the n entries of the row-major
// matrices, element by element: the very operations of the Eigen
// expressions they stand for (rk = a; m = s + h a; rk += w b; s += c (rk +
// 1 b)), fused into one pass per stage and run 4 at a time where there is
// AVX2.
AEROID_VECTOR_CLONES void FirstStageSums(const double* __restrict s, const double* __restrict a,
                                         double h, int n, double* __restrict rk,
                                         double* __restrict m) {
  for (int e = 0; e < n; ++e) {
    rk[e] = a[e];
    m[e] = s[e] + h * a[e];
  }
}
AEROID_VECTOR_CLONES void MidStageSums(const double* __restrict s, const double* __restrict b,
                                       double w, double h, int n, double* __restrict rk,
                                       double* __restrict m) {
  for (int e = 0; e < n; ++e) {
    rk[e] = rk[e] + w * b[e];
    m[e] = s[e] + h * b[e];
  }
}
AEROID_VECTOR_CLONES void LastStageSums(const double* __restrict rk, const double* __restrict b,
                                        double c, int n, double* __restrict s) {
  for (int e = 0; e < n; ++e) s[e] = s[e] + c * (rk[e] + 1.0 * b[e]);
}

// Whether the n doubles at v are all finite, by their bits: adding one to
// the exponent field of a magnitude sets its top bit exactly for an
// infinity or a NaN. Integer ORs vectorise; Eigen's allFinite() went
// element by element at every stage point.
bool AllFinite(const double* v, int n) {
  uint64_t top = 0;
  for (int e = 0; e < n; ++e)
    top |= (std::bit_cast<uint64_t>(v[e]) & 0x7fffffffffffffffULL) + 0x0010000000000000ULL;
  return (top & 0x8000000000000000ULL) == 0;
}

constexpr double kMinAirspeed = 1.0;     // m/s
constexpr double kMaxAbsTheta = 1.5533;  // rad, 89 deg

// Departure: a non-finite state, |theta| near 90 deg, or no airspeed; `h`
// (the outputs of x) is filled on the way.
bool Diverged(const StateVector& x, const Eigen::Vector3d& wind_ned, StateOutputs* h) {
  if (!x.allFinite()) return true;
  if (std::abs(x[kStateTheta]) > kMaxAbsTheta) return true;
  *h = EvaluateStateOutputs(x, wind_ned);
  return !(h->value[0] > kMinAirspeed);
}

// The same test at a Heun or RK4 stage point, where the outputs are not
// needed: the airspeed alone (EvaluateStateOutputs with its derivatives was
// a twentieth of the run there).
bool StageDiverged(const StateVector& x, const Eigen::Vector3d& wind_ned) {
  if (!x.allFinite()) return true;
  if (std::abs(x[kStateTheta]) > kMaxAbsTheta) return true;
  Eigen::Vector3d vel_air = x.segment<3>(kStateU);
  if (!wind_ned.isZero())
    vel_air -= BodyFromNed(x[kStatePhi], x[kStateTheta], x[kStatePsi]) * wind_ned;
  return !(vel_air.norm() > kMinAirspeed);
}

}  // namespace

bool RunSimpleFilter(const Aircraft& aircraft, const IncrementModel& model, const FilterData& data,
                     const FilterSettings& settings, const FilterColumns& columns,
                     const FilterValues& values, bool want_jacobians, ManeuverResiduals* out,
                     FilterTrace* trace) {
  const int n = data.num_samples();
  const int nout = static_cast<int>(data.fitted.size());
  const int ng = columns.num_global(), nl = columns.num_local(), nc = ng + nl;
  const int nu = aircraft.num_inputs();
  const int ninc = static_cast<int>(columns.increment_parameters.size());
  AEROID_CHECK(data.inputs.rows() == nu && data.measured.cols() == n && data.dt > 0.0);
  AEROID_CHECK(static_cast<int>(values.increment.size()) == model.parameter_count());
  AEROID_CHECK(values.local.size() == 0 || values.local.size() == nl);
  const Eigen::VectorXd local = values.local.size() == 0 ? Eigen::VectorXd::Zero(nl) : values.local;

  AEROID_CHECK(values.global_bias.empty() ||
               values.global_bias.size() == columns.global_output_biases.size());
  // Output biases (zero for outputs without a bias column): the archive's
  // (global columns) and the maneuver's (local columns), by output and column.
  Eigen::Matrix<double, kAeroOutputCount, 1> bias =
      Eigen::Matrix<double, kAeroOutputCount, 1>::Zero();
  struct BiasColumn {
    int output;
    int column;
  };
  std::vector<BiasColumn> bias_columns;
  for (size_t b = 0; b < columns.global_output_biases.size(); ++b) {
    const int o = static_cast<int>(columns.global_output_biases[b]);
    if (!values.global_bias.empty()) bias[o] += values.global_bias[b];
    bias_columns.push_back({o, columns.first_global_bias() + static_cast<int>(b)});
  }
  const int first_bias = static_cast<int>(columns.initial_states.size());
  for (size_t b = 0; b < columns.output_biases.size(); ++b) {
    const int o = static_cast<int>(columns.output_biases[b]);
    bias[o] += local[first_bias + b];
    bias_columns.push_back({o, ng + first_bias + static_cast<int>(b)});
  }

  Aircraft ac = WithIncrement(aircraft, model, values.increment);
  ac.engine_scale = values.engine_scale;
  const Eigen::Vector3d wind = ac.wind_ned;

  out->residuals.setZero(static_cast<Eigen::Index>(n) * nout);
  if (want_jacobians) {
    // Every row is written below (zero where a measurement is missing).
    out->jac_global.resize(out->residuals.size(), ng);
    out->jac_local.resize(out->residuals.size(), nl);
  } else {
    out->jac_global.resize(0, 0);
    out->jac_local.resize(0, 0);
  }
  if (trace) {
    trace->outputs.setConstant(kAeroOutputCount, n, std::numeric_limits<double>::quiet_NaN());
    trace->states.resize(kStateSize, n);
  }

  std::array<double, kStateSize> kappa_nominal;
  for (int s = 0; s < kStateSize; ++s)
    kappa_nominal[s] = settings.clamped[s]           ? 0.0
                       : std::isinf(settings.tau[s]) ? 1.0
                                                     : std::exp(-data.dt / settings.tau[s]);

  const bool updates =
      std::any_of(kappa_nominal.begin(), kappa_nominal.end(), [](double k) { return k != 1.0; });
  // d x_meas / d theta is non-zero only in the bias columns of state outputs.
  auto meas_sens = [&](const MeasuredState& m, int s, const BiasColumn& b) -> double {
    return b.output < kStateOutputCount ? -m.d_outputs(s, b.output) : 0.0;
  };
  auto measured_outputs = [&](int i) {
    Eigen::Matrix<double, kStateOutputCount, 1> z =
        data.measured.col(i).head<kStateOutputCount>() - bias.head<kStateOutputCount>();
    if (data.to_cg.cols() > 0) z += data.to_cg.col(i);
    return z;
  };

  // Estimated delays: d x_meas / d tau through the advancing correction
  // (zero for a held start value).
  const size_t num_delays = columns.global_air_data_delays.size();
  const int first_delay = columns.first_global_delay();
  AEROID_CHECK(!want_jacobians || data.to_cg_delay_rate.size() == num_delays);
  auto delay_meas_sens = [&](const MeasuredState& m, int s, size_t c, int i, bool start) {
    double d = 0.0;
    for (int o = 0; o < 3; ++o)
      if (!(start && std::isfinite(data.initial_outputs[o])))
        d += m.d_outputs(s, o) * data.to_cg_delay_rate[c](o, i);
    return d;
  };
  // Initial condition: h^-1 of the first sample plus the corrections.
  StateVector x = data.default_state;
  Sens sens = Sens::Zero(kStateSize, want_jacobians ? nc : 0);
  {
    Eigen::Matrix<double, kStateOutputCount, 1> z0 = measured_outputs(0);
    for (int o = 0; o < kStateOutputCount; ++o)
      if (std::isfinite(data.initial_outputs[o])) z0[o] = data.initial_outputs[o];  // held
    const MeasuredState m = MeasuredStateFromOutputs(z0, wind);
    for (int s = 0; s < kStateSize; ++s) {
      if (!m.measured[s]) continue;
      x[s] = m.x[s];
      if (want_jacobians) {
        for (const BiasColumn& b : bias_columns) {
          const bool held =
              b.output < kStateOutputCount && std::isfinite(data.initial_outputs[b.output]);
          sens(s, b.column) = held ? 0.0 : meas_sens(m, s, b);
        }
        for (size_t c = 0; c < num_delays; ++c)
          sens(s, first_delay + c) = delay_meas_sens(m, s, c, 0, true);
      }
    }
    for (size_t c = 0; c < columns.initial_states.size(); ++c) {
      x[columns.initial_states[c]] += local[c];
      if (want_jacobians) sens(columns.initial_states[c], ng + c) += 1.0;
    }
  }

  IncrementAtPoint point(ac, model, values.increment);
  StateJacobian jac;
  DynamicsOutputs dyn;
  InputVector u(nu);
  // Output sensitivities row-major: their rows are the Jacobian's rows.
  Eigen::Matrix<double, kStateOutputCount, Eigen::Dynamic, Eigen::RowMajor> dy_state(
      kStateOutputCount, want_jacobians ? nc : 0);
  Eigen::Matrix<double, 3, Eigen::Dynamic, Eigen::RowMajor> dy_accel(3, want_jacobians ? nc : 0);
  Sens a_sens(kStateSize, want_jacobians ? nc : 0);
  Eigen::Matrix<double, kAeroOutputCount, 1> yhat;
  const int col_ke = ninc;

  Sens b_sens(kStateSize, want_jacobians ? nc : 0), s_mid(kStateSize, want_jacobians ? nc : 0);
  StateVector x_mid, rk_k;
  Sens rk_sum(kStateSize, want_jacobians ? nc : 0);
  // d [xdot; specific force] / d C per Coefficient; only the columns of
  // coefficient_used are filled.
  Eigen::Matrix<double, DynamicsJacobian::kRows, kCoefficientCount> d_stab;
  std::array<bool, kCoefficientCount> coefficient_used{};
  std::vector<int> column_coefficient(ninc);  // Coefficient of each increment column
  for (int c = 0; c < ninc; ++c) {
    column_coefficient[c] =
        static_cast<int>(model.parameter_coefficient(columns.increment_parameters[c]));
    coefficient_used[column_coefficient[c]] = true;
  }
  // The increment columns in runs of one coefficient each (slot = the
  // Coefficient), and their parameter gradients at the current point.
  const std::vector<Rk4Transition::ColumnRun> coefficient_runs =
      Rk4Transition::RunsOf(column_coefficient);
  std::vector<double> column_gradient(ninc);
  // RK4 with many columns propagates its sensitivities by the step's
  // transition (rk4_transition.h): the stages on |L| + 4 nd columns, then
  // one product with S, instead of four products with S of nc columns. Its
  // directions: one per coefficient the free parameters belong to, and K_e.
  std::array<int, kCoefficientCount> coefficient_slot;
  coefficient_slot.fill(-1);
  int num_directions = 0;
  for (int coef = 0; coef < kCoefficientCount; ++coef)
    if (coefficient_used[coef]) coefficient_slot[coef] = num_directions++;
  if (columns.engine_scale) ++num_directions;
  const bool use_transition = want_jacobians && settings.prediction == FilterPrediction::kRk4 &&
                              nc >= TransitionMinColumns(num_directions);
  Rk4Transition transition;
  Rk4Transition::Directions directions = Rk4Transition::Directions::Zero();
  std::vector<int> slot(use_transition ? nc : 0, -1);  // direction of each column, -1: none
  std::vector<Rk4Transition::ColumnRun> runs;
  std::array<std::vector<double>, 4> stage_gradient;  // g_k per column (1 for K_e)
  Sens s_next;
  if (use_transition) {
    for (int c = 0; c < ninc; ++c) slot[c] = coefficient_slot[column_coefficient[c]];
    if (columns.engine_scale) slot[col_ke] = num_directions - 1;
    runs = Rk4Transition::RunsOf(slot);
    for (auto& g : stage_gradient) {
      g.assign(nc, 0.0);
      if (columns.engine_scale) g[col_ke] = 1.0;
    }
  }
  // The rows of omega_dot's sensitivities are outputs (pdot, qdot, rdot; the
  // accelerometer away from the CG) beside the prediction.
  const bool accelerometer_offset = !data.sensors.accelerometer.isZero();
  const bool rate_rows =
      accelerometer_offset || std::any_of(data.fitted.begin(), data.fitted.end(), [](AeroOutput o) {
        return static_cast<int>(o) >= kFirstAngularAccelerationOutput;
      });
  // xdot at (xs, u) and the sensitivities' rate A S + B; with `accel` also
  // the specific-force outputs and their Jacobian. With `stage` >= 0 (the
  // transition's stage 0..3) the rate is not formed: the stage's A and
  // directions go to `transition` (stage 0 starts it from s), and with
  // `accel` only the rows of omega_dot are formed, if outputs need them.
  auto dynamics = [&](const StateVector& xs, const Sens& s, StateVector* xdot_out, Sens* sdot,
                      bool accel, int stage) {
    // Only the state columns are needed: K_e and the coefficient columns come
    // in closed form, the input columns are never used.
    // The increment is evaluated once, by `point`: its flight-variable
    // Jacobian feeds the state Jacobian, its parameter gradients the columns.
    *xdot_out = want_jacobians ? StateDerivativeWithStateJacobian(ac, xs, u, &jac, &dyn, &point)
                               : StateDerivative(ac, xs, u, &dyn);
    if (accel) {
      yhat.segment<3>(kFirstSpecificForceOutput) =
          dyn.specific_force_body + bias.segment<3>(kFirstSpecificForceOutput);
      yhat.segment<3>(kFirstAngularAccelerationOutput) =
          xdot_out->segment<3>(kStateP) + bias.segment<3>(kFirstAngularAccelerationOutput);
    }
    if (!AllFinite(xdot_out->data(), kStateSize) || !AllFinite(yhat.data(), kAeroOutputCount))
      return false;
    if (!want_jacobians) return true;
    const IncrementEvaluation& eval = point.evaluation();
    const CoefficientRotation& t = point.rotation();
    // d [xdot; sf] / d C, only the columns of the coefficients the free
    // parameters belong to, from the non-zeros of t (two or three a column):
    // the whole 15 x 6 by 6 x 10 product was a tenth of the run.
    for (int coef = 0; coef < kCoefficientCount; ++coef) {
      if (!coefficient_used[coef]) continue;
      d_stab.col(coef).setZero();
      for (int r = 0; r < 6; ++r)
        if (t(r, coef) != 0.0) d_stab.col(coef) += t(r, coef) * jac.d_increment.col(r);
    }
    if (accel) SparseTimes(jac.d_specific_force, s, &dy_accel);
    if (stage >= 0) {
      for (int coef = 0; coef < kCoefficientCount; ++coef)
        if (coefficient_slot[coef] >= 0)
          directions.col(coefficient_slot[coef]) = d_stab.block<kStateSize, 1>(0, coef);
      if (columns.engine_scale)
        directions.col(num_directions - 1) = jac.d_engine_scale.head<kStateSize>();
      double* g = stage_gradient[stage].data();
      for (int c = 0; c < ninc; ++c)
        g[c] = eval.d_coefficient_d_parameter[columns.increment_parameters[c]];
      if (stage == 0) transition.Begin(s, num_directions, data.dt);
      transition.Stage(stage, jac.d_state, directions);
      if (accel && rate_rows) {
        auto rows = sdot->middleRows<3>(kStateP);
        SparseTimes(jac.d_state.middleRows<3>(kStateP), s, &rows);
      }
    } else {
      SparseTimes(jac.d_state, s, sdot);
    }
    // The increment columns, g_c d_stab(:, coefficient of c), row by row
    // over the runs of columns of one coefficient (contiguous in the
    // row-major rates), skipping the rows where d_stab is zero: the rates
    // come from SparseTimes, whose zeros are +0, so a skipped +-0 would
    // have changed no bit (nor would the columns with g_c = 0 skipped
    // before). Down the strided columns this was a third of the lambda.
    const bool rates_only = stage >= 0;
    double* __restrict gc = column_gradient.data();
    for (int c = 0; c < ninc; ++c)
      gc[c] = eval.d_coefficient_d_parameter[columns.increment_parameters[c]];
    auto add_increment_columns = [&](int stab_row, double* __restrict o) {
      for (const Rk4Transition::ColumnRun& run : coefficient_runs) {
        const double d = d_stab(stab_row, run.slot);
        if (d == 0.0) continue;
        for (int c = run.first; c < run.end; ++c) o[c] += gc[c] * d;
      }
    };
    if (!rates_only || (accel && rate_rows)) {
      // The rows of the Euler angles and the position are +0 in d_stab
      // (StateJacobian::d_increment), so they would add nothing.
      const int first = rates_only ? kStateP : 0, end = kStateP + 3;
      for (int r = first; r < end; ++r) add_increment_columns(r, sdot->row(r).data());
    }
    if (accel)
      for (int r = 0; r < 3; ++r) add_increment_columns(kStateSize + r, dy_accel.row(r).data());
    if (columns.engine_scale) {
      if (!rates_only)
        sdot->col(col_ke) += jac.d_engine_scale.head<kStateSize>();
      else if (accel && rate_rows)
        sdot->col(col_ke).segment<3>(kStateP) += jac.d_engine_scale.segment<3>(kStateP);
      if (accel) dy_accel.col(col_ke) += jac.d_engine_scale.tail<3>();
    }
    if (accel) {
      for (const BiasColumn& b : bias_columns)
        if (b.output >= kFirstSpecificForceOutput && b.output < kFirstAngularAccelerationOutput)
          dy_accel(b.output - kFirstSpecificForceOutput, b.column) += 1.0;
    }
    return true;
  };

  StateOutputs h;
  AirDataDelayLine delay(data.sensors, data.dt, want_jacobians ? nc : 0, num_delays > 0);
  std::array<double, 3> delay_rate{};
  Eigen::Matrix3d acc_d_omega, acc_d_omega_dot;
  Eigen::Matrix<double, kStateOutputCount, 1> h_value;
  // One sample's Jacobian rows, column-major like the maneuver's Jacobian,
  // so that each of its columns is stored as one contiguous piece (the
  // row-major block was read down its columns, an element at a time: half
  // the filter's own time on 90 columns).
  Eigen::MatrixXd jac_block(nout, want_jacobians ? nc : 0);
  MeasuredState m;  // of the current sample, when the states are updated
  for (int i = 0; i < n; ++i) {
    // Outputs of the predicted state.
    if (Diverged(x, wind, &h)) return false;
    AirDataAtSensors(x, wind, data.sensors, &h);
    h_value = h.value;
    if (want_jacobians) {
      SparseTimes(h.d_state, sens, &dy_state);
      for (const BiasColumn& b : bias_columns)
        if (b.output < kStateOutputCount) dy_state(b.output, b.column) += 1.0;
    }
    if (delay.active()) {  // the air data answer tau late: y(t_i) = h(x(t_i - tau))
      delay.Push(h_value, dy_state);
      const bool rates = want_jacobians && num_delays > 0;
      delay.Read(&h_value, &dy_state, rates ? &delay_rate : nullptr);
      if (rates)
        for (size_t c = 0; c < num_delays; ++c)
          for (int channel = 0; channel < 3; ++channel)
            if (DelayColumnCovers(columns.global_air_data_delays[c], channel))
              dy_state(channel, first_delay + c) += delay_rate[channel];
    }
    yhat.head<kStateOutputCount>() = h_value + bias.head<kStateOutputCount>();
    // Update towards the measured state (none in pure output error).
    for (int s = 0; s < kStateSize && updates; ++s) {
      if (s == 0) m = MeasuredStateFromOutputs(measured_outputs(i), wind);
      if (!m.measured[s] || kappa_nominal[s] == 1.0) continue;
      const double k = kappa_nominal[s];
      const double xm = s == kStatePsi ? x[s] + WrapAngle(m.x[s] - x[s]) : m.x[s];
      x[s] = k * x[s] + (1.0 - k) * xm;
      if (want_jacobians) {
        sens.row(s) *= k;
        for (const BiasColumn& b : bias_columns)
          sens(s, b.column) += (1.0 - k) * meas_sens(m, s, b);
        for (size_t c = 0; c < num_delays; ++c)
          sens(s, first_delay + c) += (1.0 - k) * delay_meas_sens(m, s, c, i, false);
      }
    }
    // Dynamics at the updated state: accelerations now, prediction next.
    u = data.inputs.col(i);
    StateVector xdot;
    if (!dynamics(x, sens, &xdot, &a_sens, true, use_transition && i + 1 < n ? 0 : -1))
      return false;
    if (accelerometer_offset) {  // f + omegadot x r + omega x (omega x r)
      const Eigen::Vector3d omega = x.segment<3>(kStateP), omega_dot = xdot.segment<3>(kStateP);
      yhat.segment<3>(kFirstSpecificForceOutput) +=
          AccelerometerReading(Eigen::Vector3d::Zero(), omega, omega_dot,
                               data.sensors.accelerometer, &acc_d_omega, &acc_d_omega_dot);
      if (want_jacobians)
        dy_accel.noalias() += acc_d_omega.lazyProduct(sens.middleRows<3>(kStateP)) +
                              acc_d_omega_dot.lazyProduct(a_sens.middleRows<3>(kStateP));
    }
    // Residuals of this sample. Its Jacobian rows are gathered in a small
    // block first and stored column by column: row by row, every element of
    // a row would land on another page of the (column-major) Jacobian.
    for (int k = 0; k < nout; ++k) {
      const int o = static_cast<int>(data.fitted[k]);
      const double y = data.measured(o, i);
      if (!std::isfinite(y)) {
        if (want_jacobians) jac_block.row(k).setZero();
        continue;
      }
      double e = yhat[o] - y;
      if (o == static_cast<int>(AeroOutput::kPsi)) e = WrapAngle(e);
      const double w = settings.unit_weights ? 1.0 : 1.0 / data.weight[k];
      out->residuals[static_cast<Eigen::Index>(i) * nout + k] = e * w;
      if (!want_jacobians) continue;
      if (o < kStateOutputCount) {
        jac_block.row(k) = w * dy_state.row(o);
      } else if (o < kFirstAngularAccelerationOutput) {
        jac_block.row(k) = w * dy_accel.row(o - kFirstSpecificForceOutput);
      } else {  // pdot, qdot, rdot: the rows of p, q, r of the sensitivities' rate
        // Bias columns added before the weighting, so that the row is one
        // product by w (as ApplyChannelWeights weights an unweighted row).
        jac_block.row(k) = a_sens.row(kStateP + o - kFirstAngularAccelerationOutput);
        for (const BiasColumn& b : bias_columns)
          if (b.output == o) jac_block(k, b.column) += 1.0;
        jac_block.row(k) *= w;
      }
    }
    if (want_jacobians) {
      const Eigen::Index row0 = static_cast<Eigen::Index>(i) * nout;
      out->jac_global.middleRows(row0, nout) = jac_block.leftCols(ng);
      out->jac_local.middleRows(row0, nout) = jac_block.rightCols(nl);
    }
    if (trace) {
      trace->outputs.col(i) = yhat;
      trace->states.col(i) = x;
    }
    // Prediction of the next sample.
    if (i + 1 < n) {
      if (settings.prediction == FilterPrediction::kEuler) {
        x += data.dt * xdot;
        if (want_jacobians) sens += data.dt * a_sens;
      } else if (settings.prediction == FilterPrediction::kHeun) {
        // Euler predictor, trapezoidal corrector, inputs of the next sample.
        x_mid = x + data.dt * xdot;
        if (want_jacobians) s_mid = sens + data.dt * a_sens;
        u = data.inputs.col(i + 1);
        StateVector xdot_mid;
        if (StageDiverged(x_mid, wind) || !dynamics(x_mid, s_mid, &xdot_mid, &b_sens, false, -1))
          return false;
        x += 0.5 * data.dt * (xdot + xdot_mid);
        if (want_jacobians) sens += 0.5 * data.dt * (a_sens + b_sens);
      } else {
        // Classical RK4, the inputs at the half step the cubic through the
        // four samples around it (FilterSettings::cubic_inputs) or the mean
        // of its two. The sensitivities take the same four stages, so the
        // Jacobian stays exact for the discrete filter.
        const double h2 = 0.5 * data.dt;
        StateVector k_sum = xdot, k_stage;
        if (settings.cubic_inputs && i >= 1 && i + 2 < n)
          u = (9.0 * (data.inputs.col(i) + data.inputs.col(i + 1)) - data.inputs.col(i - 1) -
               data.inputs.col(i + 2)) /
              16.0;
        else
          u = 0.5 * (data.inputs.col(i) + data.inputs.col(i + 1));
        const StateVector* k_prev = &xdot;
        if (use_transition) {
          for (int stage = 1; stage <= 3; ++stage) {
            const double step = stage == 3 ? data.dt : h2;
            if (stage == 3) u = data.inputs.col(i + 1);
            x_mid = x + step * *k_prev;
            if (StageDiverged(x_mid, wind) ||
                !dynamics(x_mid, sens, &k_stage, nullptr, false, stage))
              return false;
            k_sum += (stage == 3 ? 1.0 : 2.0) * k_stage;
            rk_k = k_stage;
            k_prev = &rk_k;
          }
          x += (data.dt / 6.0) * k_sum;
          transition.Apply(sens, runs,
                           {stage_gradient[0].data(), stage_gradient[1].data(),
                            stage_gradient[2].data(), stage_gradient[3].data()},
                           &s_next);
          sens.swap(s_next);
        } else {
          // The sensitivities' sums of each stage in one pass over the
          // entries: rk_sum = A1 S + B1 and S + h/2 K1 first, then per stage
          // rk_sum += w K and the next stage's S + step K, and at the last
          // S += dt/6 rk_sum.
          const int ns = static_cast<int>(sens.size());
          if (want_jacobians)
            FirstStageSums(sens.data(), a_sens.data(), h2, ns, rk_sum.data(), s_mid.data());
          for (int stage = 1; stage <= 3; ++stage) {
            const double step = stage == 3 ? data.dt : h2;
            if (stage == 3) u = data.inputs.col(i + 1);
            x_mid = x + step * *k_prev;
            if (StageDiverged(x_mid, wind) || !dynamics(x_mid, s_mid, &k_stage, &b_sens, false, -1))
              return false;
            const double w = stage == 3 ? 1.0 : 2.0;
            k_sum += w * k_stage;
            if (want_jacobians) {
              if (stage < 3)
                MidStageSums(sens.data(), b_sens.data(), w, stage == 2 ? data.dt : h2, ns,
                             rk_sum.data(), s_mid.data());
              else
                LastStageSums(rk_sum.data(), b_sens.data(), data.dt / 6.0, ns, sens.data());
            }
            rk_k = k_stage;
            k_prev = &rk_k;
          }
          x += (data.dt / 6.0) * k_sum;
        }
      }
    }
  }
  return true;
}

}  // namespace aeroid
