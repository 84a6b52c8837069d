#!/usr/bin/env python3
"""Derive the tower's first fore-aft assumed-mode properties for fowtccd.

Reads the ElastoDyn tower file of the IEA-15-240-RWT-UMaineSemi OpenFAST
deck (../shared/data/openfast-model/..., not part of this repository) and
prints the integrated quantities that data/iea15-volturnus-s.yaml holds
under `tower:`. Run from the project root:

    python3 scripts/derive_tower_modal.py [path/to/ElastoDyn_tower.dat]

Method (assumed modes, as ElastoDyn does for its own tower modes):
  h = height above the tower base, L = flexible length, x = h / L,
  phi(x) = sum_k c_k x^k (k = 2..6, the file's TwFAM1Sh coefficients),
  M_t  = int mu phi^2 dh + m_rna                     generalized mass
  K_t  = int EI phi''^2 dh - g int m_above(h) phi'^2 dh   (gravity softening)
  M12  = int mu phi z dh + m_rna z_rna               pitch-tower coupling
  K12  = -g (int mu phi dh + m_rna)                  gravity coupling
with z the height above still water, RNA lumped at the tower top for the
mode (phi = 1) and at its CG height z_rna for the rigid-body terms.
Only numpy is needed.
"""
import sys
import numpy as np

G = 9.80665
TOWER_BASE_M = 15.0        # ElastoDyn TowerBsHt
TOWER_TOP_M = 144.386      # ElastoDyn TowerHt
M_RNA_KG = 991000.0        # RAFT VolturnUS-S.yaml mRNA
Z_RNA_M = 149.0            # FACTS.md: RNA CG ~149 m above SWL

path = sys.argv[1] if len(sys.argv) > 1 else (
    "../shared/data/openfast-model/IEA-15-240-RWT-UMaineSemi/"
    "IEA-15-240-RWT-UMaineSemi_ElastoDyn_tower.dat")
lines = open(path).read().splitlines()
rows, coeffs = [], []
for i, ln in enumerate(lines):
    if ln.strip().startswith("(-)"):
        j = i + 1
        while not lines[j].startswith("---"):
            rows.append([float(v) for v in lines[j].split()[:3]])
            j += 1
    if "TwFAM1Sh" in ln:
        coeffs.append(float(ln.split()[0]))
rows = np.array(rows)
assert len(coeffs) == 5, "expected five TwFAM1Sh coefficients"
L = TOWER_TOP_M - TOWER_BASE_M
x = np.linspace(0.0, 1.0, 4001)
h = x * L
mu = np.interp(x, rows[:, 0], rows[:, 1])
ei = np.interp(x, rows[:, 0], rows[:, 2])
k = np.arange(2, 7)
c = np.array(coeffs)
phi = (c[None, :] * x[:, None] ** k).sum(1)
dphi = (c[None, :] * k * x[:, None] ** (k - 1)).sum(1) / L
ddphi = (c[None, :] * k * (k - 1) * x[:, None] ** (k - 2)).sum(1) / L**2
z = TOWER_BASE_M + h
trap = lambda f: np.trapz(f, h)
m_tower = trap(mu)
# mass above each station (tower part above plus the RNA)
m_above = M_RNA_KG + np.array([np.trapz(mu[i:], h[i:]) for i in range(len(h))])
out = {
    "mass_kg": m_tower,
    "cg_height_m": trap(mu * z) / m_tower,
    "modal_mass_kg": trap(mu * phi**2) + M_RNA_KG,
    "modal_stiffness_Npm": trap(ei * ddphi**2) - G * trap(m_above * dphi**2),
    "coupling_mass_kgm": trap(mu * phi * z) + M_RNA_KG * Z_RNA_M,
    "coupling_stiffness_Nprad": -G * (trap(mu * phi) + M_RNA_KG),
    "mode_slope_top_1pm": dphi[-1],
    "pitch_inertia_swl_kgm2": trap(mu * z**2),
    "first_moment_swl_kgm": trap(mu * z),
    "modal_first_moment_kg": trap(mu * phi),
    "moment_arm_base_kgm": trap(mu * (z - TOWER_BASE_M) * z),
    "modal_moment_arm_base_kgm": trap(mu * phi * (z - TOWER_BASE_M)),
}
for key, val in out.items():
    print(f"{key}: {val:.6g}")
