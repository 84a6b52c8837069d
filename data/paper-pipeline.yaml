# The paper authors' pipeline choices, as switches over fowtccd's default.
#
# Only what differs is written here: every other key comes from the base,
# merged key by key (docs/cli.md, "Study files"), its table files resolved
# against the base's folder. Sources as in the base:
#   FACTS, FORMULATION  ../shared/reference/FACTS.md, FORMULATION.md
# Not expressed here (no switch for them in fowtccd): the authors' torque and
# pitch bounds from the operating-point table's range, their replacement of
# models above 6 deg of platform pitch, and mooring (off in their example,
# CompMooring 0; fowtccd keeps its mooring stiffness). The cost section is
# the base's.
schema_version: 1
base: iea15-volturnus-s.yaml
name: IEA-15MW on VolturnUS-S (the paper authors' pipeline)

platform:
  # The paper's WEIS pipeline (examples/14_level2ccd of the authors' fork)
  # had HydroDyn read the nominal platform's WAMIT files for every design,
  # so the hydrostatic pitch stiffness was the nominal hull's
  # (platform.wamit_hydrostatic_pitch_stiffness_Nmprad) at every plant;
  # only mass, inertia, CG and displaced volume followed the geometry
  # (FACTS). fowtccd's default takes each design's own waterplane and
  # volume, with which the small-diameter corner, e.g. (36, 6) m, has no
  # static pitch stability (the paper notes that hydrostatic stability was
  # not evaluated).
  hydrostatics: nominal

constraints:
  # omega_max,2 = (1 + 0.2) x PC_RefSpd, the one generator-speed bound of
  # the authors' code (WEIS dtqp_wrapper.py with the overspeed flag off;
  # FORMULATION). The default keeps the paper's Table 1 value 0.7850
  # (omega_max,1, below rated speed): the paper does not say which bound its
  # LCOE study used.
  gen_speed_max_radps: 0.9424
  # The authors' code bounds no output (OutputCon_flag False; FORMULATION).
  # The default keeps the paper's Table 1 bounds on tower-base fore-aft shear
  # and side-to-side moment, as the paper states its problem.
  output_bounds: false
