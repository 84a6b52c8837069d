// Frequency responses and H-infinity distances of linear models.
//
// For a channel (output state i, input j) the transfer function is
//   G(s) = e_i^T (s I - A)^{-1} B e_j,
// evaluated on s = j omega. The H-infinity norm of a SISO difference
// G_1 - G_2 is max_omega |G_1(j omega) - G_2(j omega)| (for SISO the maximum
// singular value is the modulus). It is found by a dense log-spaced sweep
// followed by golden-section refinement around the largest sample, so peaks
// of lightly damped modes are not missed between samples.
#ifndef FOWTCCD_CORE_LPV_FREQUENCY_RESPONSE_H_
#define FOWTCCD_CORE_LPV_FREQUENCY_RESPONSE_H_

#include <Eigen/Core>
#include <complex>

namespace fowtccd {

struct SweepOptions {
  double omega_min_radps = 1e-3;
  double omega_max_radps = 30.0;
  int points = 1500;
};

std::complex<double> ChannelResponse(const Eigen::MatrixXd& A,
                                     const Eigen::MatrixXd& B, int state,
                                     int input, double omega_radps);

struct HinfResult {
  double norm = 0;        // max |G1 - G2|
  double omega_radps = 0; // where
  double reference = 0;   // max |G1| (for a relative figure)
};

// || G1 - G2 ||_inf for one channel of two models with the same dimensions.
HinfResult HinfDistance(const Eigen::MatrixXd& A1, const Eigen::MatrixXd& B1,
                        const Eigen::MatrixXd& A2, const Eigen::MatrixXd& B2,
                        int state, int input, const SweepOptions& options = {});

}  // namespace fowtccd

#endif  // FOWTCCD_CORE_LPV_FREQUENCY_RESPONSE_H_
