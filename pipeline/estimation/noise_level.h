// Measurement-noise level of a sampled channel, estimated from the data alone:
// the robust spread of the second difference, which removes any signal that is
// smooth at the sampling rate. For white noise of rms sigma the second
// difference has variance 6 sigma^2, so
//   sigma ~ 1.4826 * MAD(d2) / sqrt(6).
// Used for the channel weights W_j of the cost (paper Eq. 5) where no
// kinematic-stage estimate exists.
#pragma once

#include <Eigen/Core>

namespace aeroid {

// Returns 0 for fewer than 5 samples or a noise-free (piecewise linear) signal.
double EstimateNoiseRms(const Eigen::VectorXd& samples);

}  // namespace aeroid
