# fowtccd default study: IEA-15-240-RWT on the UMaine VolturnUS-S semisubmersible.
#
# Every number carries its source. Abbreviations:
#   ED      OpenFAST ElastoDyn input of IEA-15-240-RWT-UMaineSemi (NREL/ROSCO
#           Examples/Test_Cases, commit fc11f439), see ../shared/data/SOURCES.md
#   TWR     scripts/derive_tower_modal.py run on that deck's ElastoDyn tower file
#   RAFT    WISDEM/RAFT designs/VolturnUS-S.yaml
#   ROSCO   the deck's ROSCO tuning yaml
#   FACTS   ../shared/reference/FACTS.md (values derived there, formula stated)
#   PAPER   Sundarrajan et al., the seed paper, Table 1 and Sec. 5
#   IEC     IEC 61400-1 ed. 3, normal turbulence model
# SI units; the unit is in every key name.
schema_version: 1
name: IEA-15MW on VolturnUS-S (fowtccd default)

environment:
  gravity_mps2: 9.80665            # ED Gravity
  air_density_kgpm3: 1.225         # RAFT site.rho_air
  water_density_kgpm3: 1025.0      # RAFT site.rho_water

turbine:
  rotor:
    # Resampled from the ROSCO Cp_Ct_Cq table by tools/resample_rotor_table
    # (scripts/make-rotor-table.sh); accuracy stated in docs/model.md.
    performance_table: iea15_rotor_performance.txt
    tip_radius_m: 120.97           # ED TipRad
    hub_height_m: 150.0            # RAFT turbine.hHub
    shaft_tilt_deg: 6.0            # ED ShftTilt (-6 deg, nose up)
    rotor_inertia_kgm2: 3.106e8    # FACTS rotor + hub inertia
  drivetrain:
    gearbox_ratio: 1.0             # ED GBRatio (direct drive)
    generator_efficiency: 0.9655   # FACTS, 2020 deck
    generator_inertia_kgm2: 1.836784e6  # ED GenIner
  schedule:
    rated_power_W: 15.0e6          # FACTS / ROSCO rated_power
    rated_gen_speed_radps: 0.7916813478  # ROSCO rated_rotor_speed (x gearbox 1)
    min_gen_speed_radps: 0.523598775     # ROSCO vs_minspd (5 rpm)
    optimal_tsr: 9.0               # ROSCO TSR_operational
    fine_pitch_rad: 0.0            # FACTS: pitch 0 deg up to rated
    max_pitch_rad: 0.5236          # 30 deg: last column of the Cp table
    cut_in_wind_mps: 3.0           # FACTS
    cut_out_wind_mps: 25.0         # FACTS
    # Minimum blade pitch and maximum generator speed versus wind (peak
    # shaving, region 2.5): ROSCO's PS_BldPitchMin (DISCON) and OpenFAST's
    # below-rated operating points (SS2py.mat), derived by
    # tools/make_peak_shaving_table (scripts/make-peak-shaving-table.sh).
    peak_shaving_table: iea15_peak_shaving.txt
  rna:
    mass_kg: 991000.0              # RAFT turbine.mRNA
    cg_height_m: 149.0             # FACTS (RNA CG ~149 m above SWL)
    cg_upwind_m: 7.4               # FACTS (RNA CG ~7.4 m upwind of the tower axis)

tower:
  base_height_m: 15.0              # ED TowerBsHt
  top_height_m: 144.386            # ED TowerHt
  mass_kg: 1.46666e6               # TWR (FACTS: 1,467 t)
  cg_height_m: 58.1869             # TWR (FACTS: 58.2 m)
  damping_ratio: 0.01              # ED tower file TwrFADmp(1) = 1 %
  modal_mass_kg: 1.09343e6         # TWR (FACTS: 1.05e6 with a lighter RNA)
  modal_stiffness_Npm: 6.06221e6   # TWR, gravity softening included (FACTS 6.07e6)
  coupling_mass_kgm: 1.70796e8     # TWR M12 (FACTS 1.64e8)
  coupling_stiffness_Nprad: -1.21118e7  # TWR K12 (FACTS -1.17e7)
  mode_slope_top_1pm: 0.0157153    # TWR phi'(top)
  pitch_inertia_swl_kgm2: 6.39055e9     # TWR int mu z^2 dh
  modal_first_moment_kg: 244064.0       # TWR int mu phi dh
  moment_arm_base_kgm: 5.11045e9        # TWR int mu (z - z_base) z dh
  modal_moment_arm_base_kgm: 1.94765e7  # TWR int mu phi (z - z_base) dh
  # Tower aerodynamic drag (the deck's AeroDyn has TwrAero = True):
  drag_coefficient: 0.5            # AeroDyn TwrCd
  drag_area_m2: 1272.2             # int D dz: AeroDyn TwrDiam 10 m to 132 m, 6.5 m at top
  drag_center_height_m: 78.7       # area centroid above SWL (same table)
  drag_center_mode_value: 0.236    # TwFAM1Sh polynomial at the centroid (x = 0.492)

platform:
  nominal_column_spacing_m: 51.75  # RAFT outer_column rA x
  nominal_column_diameter_m: 12.5  # RAFT outer_column d
  central_column_diameter_m: 10.0  # RAFT center_column d
  draft_m: 20.0                    # RAFT column rA z
  freeboard_m: 15.0                # RAFT column rB z
  pontoon_width_m: 12.5            # RAFT pontoon d[0]
  pontoon_height_m: 7.0            # RAFT pontoon d[1]
  pontoon_center_depth_m: 16.5     # RAFT pontoon z
  pontoon_inner_radius_m: 5.0      # RAFT pontoon rA x
  strut_diameter_m: 0.91           # RAFT upper_support d
  strut_height_m: 14.545           # RAFT upper_support z
  shell_thickness_m: 0.05          # RAFT t
  steel_density_kgpm3: 7850.0      # RAFT rho_shell
  junction_volume_m3: 641.0        # FACTS (calibrates V to 20,206 m^3)
  hull_steel_mass_nominal_kg: 3.914e6    # FACTS hull steel
  fixed_ballast_mass_kg: 2.540e6         # FACTS; RAFT l_fill 1.4 m x rho 5000 in outer columns
  fixed_ballast_density_kgpm3: 5000.0    # RAFT outer_column rho_fill
  transition_piece_mass_kg: 1.0e5        # FACTS (100 t transition piece)
  platform_mass_nominal_kg: 1.7838e7     # ED PtfmMass
  pitch_inertia_cg_nominal_kgm2: 1.2507e10  # ED PtfmPIner
  added_pitch_inertia_nominal_kgm2: 1.25e10 # FACTS A55 (WAMIT, low frequency)
  transverse_added_mass_coefficient: 1.0    # RAFT Ca
  end_added_mass_coefficient: 0.6           # RAFT CaEnd
  quadratic_pitch_drag_Nms2: 1.68e10        # FACTS quadratic pitch drag
  # fowtccd model-validity limit (not a design constraint): linear
  # hydrostatics and small-angle kinematics; steeper trims are rejected.
  max_static_pitch_deg: 15.0
  # Where the hydrostatic pitch stiffness rho g (I_wp + V z_B) comes from
  # (core/model/platform.h): `geometric`, each design's own waterplane and
  # displaced volume (fowtccd's model; RAFT and FloatingSE's metacentric
  # height agree: FACTS), or `nominal`, the WAMIT value below at every design
  # (the paper's WEIS pipeline: data/paper-pipeline.yaml).
  hydrostatics: geometric
  # FACTS: the nominal hull's WAMIT C(5,5) = 2.182173e5 m^4, x rho g with
  # this file's water_density_kgpm3 1025 and gravity_mps2 9.80665. Used only
  # when hydrostatics is nominal (kept here with its source either way).
  wamit_hydrostatic_pitch_stiffness_Nmprad: 2.19348e9

mooring:
  pitch_stiffness_nominal_Nmprad: 2.6e8  # FACTS mooring pitch stiffness

plant_grid:                        # PAPER Sec. 3.4: 7 x 7 full factorial
  column_spacing_m: {min: 36.0, max: 78.0, count: 7}
  column_diameter_m: {min: 6.0, max: 24.0, count: 7}

linearization:
  # PAPER: w_min 3, w_max 25 m/s; 1 m/s steps (23 models per plant)
  wind_speeds_mps: [3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19,
                    20, 21, 22, 23, 24, 25]
  threads: 0                       # 0 = all hardware threads

wind_cases:                        # PAPER Sec. 5 / FORMULATION: DLC 1.1, 11 cases
  mean_speeds_mps: [4, 6, 8, 10, 12, 14, 16, 18, 20, 22, 24]
  seeds: [1001, 1002, 1003, 1004, 1005, 1006, 1007, 1008, 1009, 1010, 1011]
  horizon_s: 600.0                 # issue 4 default horizon
  time_step_s: 0.05                # FORMULATION (TurbSim 0.05 s)
  turbulence_reference_intensity: 0.14   # IEC class B
  turbulence_scale_parameter_m: 42.0     # IEC Lambda_1 for z_hub > 60 m

constraints:                       # PAPER Table 1
  gen_speed_max_radps: 0.7850
  platform_pitch_max_deg: 6.0
  gen_torque_max_Nm: 19.8e6
  blade_pitch_max_rad: 0.3948
  tower_base_shear_max_N: 5.0e6
  tower_base_ss_moment_max_Nm: 32.0e6
  # Whether Problem (OC) bounds those two outputs: true, PAPER Table 1;
  # false, none (the authors' code, OutputCon_flag False: FORMULATION).
  output_bounds: true
  # fowtccd choice (the paper is silent): state and output bounds hold from
  # t = 10 s on. The initial operating point (rated speed 0.7917 rad/s) is
  # above gen_speed_max; without a settling window every rated-region case
  # is infeasible at its first mesh interval, whatever the plant.
  bounds_start_s: 10.0

objective:                         # PAPER Eq. (OC), (powerCor), (pitchPen)
  power_weight: 1.0e-8
  torque_penalty: 1.0e-16
  pitch_penalty: 10.0
  platform_pitch_penalty: 1.0
  # What Pi_c weighs: `deviation` from the operating schedule, u - u_o(w)
  # (the paper's subproblem variables (xi_Delta, u_Delta), and its authors'
  # code, which poses the subproblem in deviation variables and expands only
  # the power term about the operating point: FORMULATION.md), or the
  # `absolute` controls u (the paper's equation read literally).
  control_penalty: deviation

# The economics of a plant (core/economics: capital cost, AEP, LCOE).
# COST: the paper's cost table, WEIS examples/14_level2ccd/turbinecost_newDV
#       (../shared/data/weis-ccd/turbinecost_newDV.mat; its fcr, wlf, OC_kW).
cost:
  fixed_charge_rate: 0.056         # COST fcr (= PAPER Table 1)
  wake_loss_factor: 0.15           # COST wlf (= PAPER Table 1)
  opex_per_kw_yr: 137.0            # COST OC_kW (= FACTS, WISDEM default)
  # Capital cost per plant design (core/economics/capital_cost.h):
  #   paper_table  the paper's cost table (turbine + ORBIT balance of system
  #                with FloatingSE's platform cost), bilinear between its
  #                30 x 30 nodes; derived from COST by
  #                scripts/make-capital-cost-table.sh;
  #   steel_mass   linear in fowtccd's hull steel mass through two corner
  #                values: replace capital_table by
  #                  capital_at_min_plant_per_kw: 4740.7   # PAPER Sec. 5.4, at (36, 6)
  #                  capital_at_max_plant_per_kw: 5407.2   # PAPER Sec. 5.4, at (78, 24)
  capital_model: paper_table
  capital_table: paper_capital_cost.txt
  # F_s, F_d of PAPER Eq. (capital-cost-sens); 1 = the nominal cost model.
  # They scale only what c_s and c_d add over the lower corner's cost.
  spacing_cost_factor: 1.0
  diameter_cost_factor: 1.0
  weibull_shape: 2.0               # PAPER Fig. (DLC weights)
  weibull_scale_mps: 11.28         # PAPER Fig. (DLC weights)
  # Case weights in the AEP (core/economics/aep.h): trapezoid (the authors'
  # code: trapezoid of P f over the case means, which covers only the 4-24
  # m/s mass, ~87 %), trapezoid_normalized, or pdf_normalized (WEIS-like,
  # f(W_i) / sum f(W_j)). The choice moves AEP and LCOE by ~15 % (OUTER-LOOP).
  aep_weighting: trapezoid

solver:
  nodes: 2500                      # PAPER Sec. 5 (2,500 equidistant points)
  # Each backend keeps its own stopping rules (CeresOcpOptions,
  # IpoptOptions; docs/ocp.md): there is no shared iteration limit or tolerance.
  backend: ceres
