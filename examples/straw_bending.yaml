# Three-point bending of a wheat straw: a chain of 25 spheres joined by Timoshenko beam bonds on
# two steel rollers 80.8 mm apart, pressed in the middle by a third roller at 20 mm/s.
# Page: docs/examples/straw_bending.md; the analysis and plot: examples/straw_bending.py.
#
# Straw (O'Dogherty et al. 1995, J. Agric. Eng. Res. 62:133-142; illustrative dimensions):
# outer diameter D = 4 mm, wall 0.4 mm, E = 5.67 GPa, tensile strength 26 MPa, wall density
# 800 kg/m³. The chain's bonds are solid discs of radius 2 mm; their modulus and strength are
# set so the chain bends and breaks like the tube (examples/straw_bending.py derives them):
#   E_bond = E I_tube / I_bond = 5.67 GPa × 7.4192e-12 / 1.2566e-11 = 3.3476 GPa
#   σ_bond = σ (I_tube / I_bond) (R̄ / (D/2))                          = 15.350 MPa
#   sphere density = 800 kg/m³ × tube area 4.5239e-6 m² × spacing 4.04 mm / sphere volume
#                  = 436.3 kg/m³ (the straw's mass per length)
domain: {lower: [-0.06, -0.012, -0.03], upper: [0.06, 0.012, 0.03]}
gravity: [0, 0, -9.81]
materials:
  - {name: straw, density: 436.3, youngs_modulus: 5.67e9, poisson_ratio: 0.3}
  - {name: steel, density: 7850, youngs_modulus: 2.0e11, poisson_ratio: 0.3}
default_interaction: {restitution: 0.3, friction: 0.3}
walls:
  - {type: cylinder, label: support_left, base: [-0.0404, -0.01, -0.007], axis: [0, 1, 0],
     radius: 0.005, length: 0.02, material: steel, inner: false}
  - {type: cylinder, label: support_right, base: [0.0404, -0.01, -0.007], axis: [0, 1, 0],
     radius: 0.005, length: 0.02, material: steel, inner: false}
  # 0.05 mm above the straw; it moves down after 2 ms of settling on the supports
  - {type: cylinder, label: loading_roller, base: [0, -0.01, 0.00705], axis: [0, 1, 0],
     radius: 0.005, length: 0.02, material: steel, inner: false,
     motion: {type: translation, velocity: [0, 0, -0.02], start: 0.002}}
particles:
  # centres 4.04 mm apart from -48.48 mm to +48.48 mm along x (a gapped packing one sphere wide)
  - type: bonded_body
    body: {type: gapped, lower: [-0.05048, -0.002, -0.002], upper: [0.0505, 0.002, 0.002],
           radius: 0.002, spacing: 0.00404}
    material: straw
bonds:
  - law: {type: beam, youngs_modulus: 3.3476e9, poisson_ratio: 0.3,
          tensile_strength: 15.350e6, shear_strength: 1.0e9}
    materials: straw
    tolerance: 0.05
bond_damping: {mass_damping: 2.0e4}  # 1/s: ~3 % of critical in the first bending mode
run: {until: 0.127}
outputs:
  - {type: series_csv, every: 2.0e-5}
  - {type: particles_vtk, every: 0.005}
  - {type: bonds_vtk, every: 0.005}
  - {type: walls_vtk, every: 0.005}
