// The reduced-order nonlinear FOWT model  xi' = f(xi, u, w; x_p),
// y = g(xi, u, w; x_p)  (docs/model.md has the derivation).
//
// States (the paper's order), SI:
//   xi = [pitch rate (rad/s), platform pitch Theta_p (rad),
//         tower-top FA velocity (m/s), tower-top FA deflection q (m),
//         generator speed omega_g (rad/s)]
// Inputs u = [generator torque tau_g (N m), blade pitch beta (rad)];
// disturbance w = rotor-effective wind (m/s).
//
// Rigid platform pitch about the still-water line coupled to the tower's
// first fore-aft mode (assumed mode, tip-normalized) and a rigid drivetrain:
//   [M11 M12; M12 M22] [Theta''; q''] =
//       [F z_hub + F_d z_d + M_oh - B_q |Theta'| Theta' - C55 Theta - K12 q;
//        F + phi'_top (F (z_hub - z_top) + M_oh) + F_d phi_d
//          - c_t q' - K_t q - K12 Theta]
//   J omega_r' = Q - N tau_g,   omega_g = N omega_r
// with relative wind v = w - z_hub Theta' - q', rotor-normal wind
// v_n = v cos(Theta + tilt), lambda = omega_r R / v_n,
// T = 1/2 rho pi R^2 Ct(lambda, beta) v_n^2 (along the shaft),
// Q = 1/2 rho pi R^2 Cp(lambda, beta) v_n^3 / omega_r, F = T cos(tilt), and
// the constant overhang moment of the RNA weight M_oh = -g m_rna d_upwind,
// and the tower drag F_d = 1/2 rho Cd A v_t |v_t| with
// v_t = w - z_d Theta' - phi_d q' at the tower's area centroid z_d.
//
// The template works for double and ceres::Jet (exact Jacobians).
#ifndef FOWTCCD_CORE_MODEL_FOWT_MODEL_H_
#define FOWTCCD_CORE_MODEL_FOWT_MODEL_H_

#include <array>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "core/config/study_config.h"
#include "core/model/platform.h"
#include "core/model/rotor_performance.h"

namespace fowtccd {

constexpr int kNumStates = 5;
constexpr int kNumControls = 2;
constexpr int kNumOutputs = 10;

enum StateIndex { kPitchRate = 0, kPitch, kTowerVel, kTowerDefl, kGenSpeed };
enum ControlIndex { kGenTorque = 0, kBladePitch };
enum OutputIndex {
  kOutGenPower = 0,   // W, eta tau_g omega_g
  kOutGenSpeed,       // rad/s
  kOutPlatformPitch,  // rad
  kOutRotorThrust,    // N, aerodynamic, along the shaft
  kOutTwrBsFxt,       // N, tower-base fore-aft shear
  kOutTwrBsMyt,       // N m, tower-base fore-aft bending moment
  kOutTwrBsMxt,       // N m, tower-base side-to-side moment (drivetrain reaction)
  kOutRotorTorque,    // N m, aerodynamic
  kOutTsr,            // -, tip-speed ratio
  kOutRotorWind,      // m/s, rotor-normal relative wind
};

const std::array<std::string, kNumStates>& StateNames();
// Model inputs as stored in linear models: [wind, torque, pitch].
const std::array<std::string, kNumControls + 1>& InputNames();
const std::array<std::string, kNumOutputs>& OutputNames();

// Every number the equations use, derived from a StudyConfig and the
// platform properties of one plant design.
struct FowtParameters {
  double gravity = 0;
  double air_density = 0;
  double rotor_radius = 0;
  double rotor_area = 0;
  double hub_height = 0;
  double shaft_tilt_rad = 0;
  double gearbox_ratio = 1;
  double gen_efficiency = 1;
  double drivetrain_inertia = 0;  // rotor side: J_rotor + N^2 J_gen
  double m11 = 0, m12 = 0, m22 = 0;
  double c55 = 0, k12 = 0, k22 = 0, c22 = 0, bq = 0;
  double overhang_moment = 0;     // N m, M_oh
  double tower_base_height = 0, tower_top_height = 0, mode_slope_top = 0;
  double top_mass = 0;            // tower + RNA
  double first_moment_swl = 0;    // sum m z (tower + RNA)
  double modal_first_moment = 0;  // sum m phi (tower + RNA)
  double base_arm_moment = 0;     // sum m (z - z_base)
  double base_arm_z_moment = 0;   // sum m z (z - z_base)
  double base_arm_modal_moment = 0;  // sum m phi (z - z_base)
  double rna_mass = 0, rna_upwind = 0;
  // Tower drag: F_d = 1/2 rho Cd A v_t |v_t| at height z_d (mode value phi_d).
  double tower_drag_factor = 0;  // 1/2 rho Cd A
  double tower_drag_height = 0, tower_drag_mode = 0;
};

FowtParameters MakeFowtParameters(const StudyConfig& config,
                                  const PlatformProperties& platform);

// f and g at (x, u, w). y may be null. x[5], u[2], xdot[5], y[kNumOutputs].
template <class T>
void EvaluateFowt(const FowtParameters& p, const RotorPerformance& rotor,
                  const T* x, const T* u, const T& wind, T* xdot, T* y) {
  using std::cos;
  using std::sin;
  const T& pitch_rate = x[kPitchRate];
  const T& pitch = x[kPitch];
  const T& tower_vel = x[kTowerVel];
  const T& tower_defl = x[kTowerDefl];
  const T omega_r = x[kGenSpeed] / p.gearbox_ratio;

  const T v_rel = wind - p.hub_height * pitch_rate - tower_vel;
  const T v_n = v_rel * cos(pitch + p.shaft_tilt_rad);
  const T tsr = omega_r * p.rotor_radius / v_n;
  const T q_dyn = 0.5 * p.air_density * p.rotor_area * v_n * v_n;
  const T thrust = q_dyn * rotor.Ct(tsr, u[kBladePitch]);
  const T aero_torque =
      q_dyn * v_n * rotor.Cp(tsr, u[kBladePitch]) / omega_r;
  const T force = thrust * std::cos(p.shaft_tilt_rad);
  const T v_tower = wind - p.tower_drag_height * pitch_rate -
                    p.tower_drag_mode * tower_vel;
  const T abs_vt = v_tower < T(0.0) ? -v_tower : v_tower;
  const T drag = p.tower_drag_factor * v_tower * abs_vt;

  const T abs_rate = pitch_rate < T(0.0) ? -pitch_rate : pitch_rate;
  const T r1 = force * p.hub_height + drag * p.tower_drag_height +
               p.overhang_moment -
               p.bq * abs_rate * pitch_rate - p.c55 * pitch - p.k12 * tower_defl;
  const T r2 = force + p.mode_slope_top *
                           (force * (p.hub_height - p.tower_top_height) +
                            p.overhang_moment) +
               drag * p.tower_drag_mode - p.c22 * tower_vel - p.k22 * tower_defl - p.k12 * pitch;
  const double det = p.m11 * p.m22 - p.m12 * p.m12;
  const T pitch_acc = (p.m22 * r1 - p.m12 * r2) / det;
  const T tower_acc = (p.m11 * r2 - p.m12 * r1) / det;
  xdot[kPitchRate] = pitch_acc;
  xdot[kPitch] = pitch_rate;
  xdot[kTowerVel] = tower_acc;
  xdot[kTowerDefl] = tower_vel;
  xdot[kGenSpeed] = p.gearbox_ratio *
                    (aero_torque - p.gearbox_ratio * u[kGenTorque]) /
                    p.drivetrain_inertia;
  if (y == nullptr) return;
  const T g_sin = p.gravity * sin(pitch);
  const T g_cos = p.gravity * cos(pitch);
  y[kOutGenPower] = p.gen_efficiency * u[kGenTorque] * x[kGenSpeed];
  y[kOutGenSpeed] = x[kGenSpeed];
  y[kOutPlatformPitch] = pitch;
  y[kOutRotorThrust] = thrust;
  y[kOutTwrBsFxt] = force + drag + g_sin * p.top_mass -
                    pitch_acc * p.first_moment_swl -
                    tower_acc * p.modal_first_moment;
  y[kOutTwrBsMyt] =
      force * (p.hub_height - p.tower_base_height) +
      drag * (p.tower_drag_height - p.tower_base_height) +
      g_sin * p.base_arm_moment +
      g_cos * (p.modal_first_moment * tower_defl - p.rna_mass * p.rna_upwind) -
      pitch_acc * p.base_arm_z_moment - tower_acc * p.base_arm_modal_moment;
  y[kOutTwrBsMxt] = p.gearbox_ratio * u[kGenTorque];
  y[kOutRotorTorque] = aero_torque;
  y[kOutTsr] = tsr;
  y[kOutRotorWind] = v_n;
}

// Reads the rotor table named by the config (config.rotor.performance_table).
std::shared_ptr<const RotorPerformance> LoadRotorPerformance(
    const StudyConfig& config);

// One plant design: parameters, platform properties and the rotor table.
class FowtModel {
 public:
  FowtModel(const StudyConfig& config,
            std::shared_ptr<const RotorPerformance> rotor,
            double column_spacing_m, double column_diameter_m);

  template <class T>
  void Evaluate(const T* x, const T* u, const T& wind, T* xdot, T* y) const {
    EvaluateFowt(params_, *rotor_, x, u, wind, xdot, y);
  }

  // Static pitch stability: C55 > 0 and the coupled pitch-tower stiffness
  // positive definite, and a ballast that closes. `reason` says why not.
  bool StaticallyStable(std::string* reason) const;

  const FowtParameters& params() const { return params_; }
  const PlatformProperties& platform() const { return platform_; }
  const RotorPerformance& rotor() const { return *rotor_; }
  const StudyConfig& config() const { return config_; }
  double column_spacing_m() const { return platform_.column_spacing_m; }
  double column_diameter_m() const { return platform_.column_diameter_m; }

 private:
  StudyConfig config_;
  std::shared_ptr<const RotorPerformance> rotor_;
  PlatformProperties platform_;
  FowtParameters params_;
};

}  // namespace fowtccd

#endif  // FOWTCCD_CORE_MODEL_FOWT_MODEL_H_
