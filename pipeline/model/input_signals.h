// Pilot input signals for flight-test maneuvers, as functions of time since
// the maneuver started: doublets, 3-2-1-1 multisteps, swept sines, pulses and
// ramp-and-hold changes. Used by the synthetic archive generator to fly the
// paper's test blocks (Tables 3 and 4); amplitudes are SI (rad, or fraction of
// power-lever travel).
//   InputSignal s = InputSignal::Multistep3211(/*start_s=*/2.0, /*unit_s=*/0.5,
//   /*amplitude=*/0.03); double de = trim_de + s.Value(t);
#pragma once

#include <string>
#include <vector>

namespace aeroid {

class InputSignal {
 public:
  // Zero everywhere.
  InputSignal() = default;
  // +a for `width_s`, then -a for `width_s`, starting at `start_s`.
  static InputSignal Doublet(double start_s, double width_s, double amplitude);
  // The 3-2-1-1 multistep: +a for 3 units, -a for 2, +a for 1, -a for 1.
  static InputSignal Multistep3211(double start_s, double unit_s, double amplitude);
  // +a from start for `width_s`.
  static InputSignal Pulse(double start_s, double width_s, double amplitude);
  // Linear frequency sweep from f0 to f1 (Hz) over `duration_s`, with raised-
  // cosine fade-in and fade-out over `taper_s` so it starts and ends at rest.
  static InputSignal SweptSine(double start_s, double duration_s, double f0_hz, double f1_hz,
                               double amplitude, double taper_s = 1.0);
  // Linear ramp from 0 to `amplitude` over `ramp_s`, held until `hold_end_s`, then
  // ramped back to 0 over `ramp_s` (hold_end_s <= start: held to the end).
  static InputSignal RampHold(double start_s, double ramp_s, double amplitude,
                              double hold_end_s = -1.0);
  // Sum of two signals.
  InputSignal operator+(const InputSignal& other) const;

  double Value(double t) const;
  // Largest |value| over [0, t_end] (sampled at 1 ms).
  double PeakAbs(double t_end) const;

 private:
  enum class Kind { kDoublet, k3211, kPulse, kSweep, kRampHold };
  struct Piece {
    Kind kind;
    double start, width, amplitude, f0 = 0, f1 = 0, taper = 0, hold_end = -1;
  };
  std::vector<Piece> pieces_;
};

}  // namespace aeroid
