// Pilot input signals (see input_signals.h).
#include "model/input_signals.h"

#include <algorithm>
#include <cmath>

#include "core/units.h"

namespace aeroid {

InputSignal InputSignal::Doublet(double start_s, double width_s, double amplitude) {
  InputSignal s;
  s.pieces_.push_back({Kind::kDoublet, start_s, width_s, amplitude});
  return s;
}
InputSignal InputSignal::Multistep3211(double start_s, double unit_s, double amplitude) {
  InputSignal s;
  s.pieces_.push_back({Kind::k3211, start_s, unit_s, amplitude});
  return s;
}
InputSignal InputSignal::Pulse(double start_s, double width_s, double amplitude) {
  InputSignal s;
  s.pieces_.push_back({Kind::kPulse, start_s, width_s, amplitude});
  return s;
}
InputSignal InputSignal::SweptSine(double start_s, double duration_s, double f0_hz, double f1_hz,
                                   double amplitude, double taper_s) {
  InputSignal s;
  s.pieces_.push_back({Kind::kSweep, start_s, duration_s, amplitude, f0_hz, f1_hz, taper_s});
  return s;
}
InputSignal InputSignal::RampHold(double start_s, double ramp_s, double amplitude,
                                  double hold_end_s) {
  InputSignal s;
  s.pieces_.push_back({Kind::kRampHold, start_s, ramp_s, amplitude, 0, 0, 0, hold_end_s});
  return s;
}
InputSignal InputSignal::operator+(const InputSignal& other) const {
  InputSignal s = *this;
  s.pieces_.insert(s.pieces_.end(), other.pieces_.begin(), other.pieces_.end());
  return s;
}

double InputSignal::Value(double t) const {
  double v = 0.0;
  for (const Piece& p : pieces_) {
    const double x = t - p.start;
    if (x < 0) continue;
    switch (p.kind) {
      case Kind::kDoublet:
        if (x < p.width)
          v += p.amplitude;
        else if (x < 2 * p.width)
          v -= p.amplitude;
        break;
      case Kind::k3211: {
        const double u = x / p.width;
        if (u < 3)
          v += p.amplitude;
        else if (u < 5)
          v -= p.amplitude;
        else if (u < 6)
          v += p.amplitude;
        else if (u < 7)
          v -= p.amplitude;
        break;
      }
      case Kind::kPulse:
        if (x < p.width) v += p.amplitude;
        break;
      case Kind::kSweep: {
        if (x >= p.width) break;
        const double k = (p.f1 - p.f0) / p.width;  // Hz/s
        const double phase = 2 * kPi * (p.f0 * x + 0.5 * k * x * x);
        double envelope = 1.0;
        if (p.taper > 0) {
          const double edge = std::min(x, p.width - x);
          if (edge < p.taper) envelope = 0.5 * (1 - std::cos(kPi * edge / p.taper));
        }
        v += p.amplitude * envelope * std::sin(phase);
        break;
      }
      case Kind::kRampHold: {
        double level = p.width > 0 ? std::min(x / p.width, 1.0) : 1.0;
        if (p.hold_end > p.start && t > p.hold_end)
          level = p.width > 0 ? std::max(0.0, 1.0 - (t - p.hold_end) / p.width) : 0.0;
        v += p.amplitude * level;
        break;
      }
    }
  }
  return v;
}

double InputSignal::PeakAbs(double t_end) const {
  double peak = 0.0;
  for (double t = 0.0; t <= t_end; t += 1e-3) peak = std::max(peak, std::abs(Value(t)));
  return peak;
}

}  // namespace aeroid
