# Tensile test of a bonded maize-stalk segment: a stiff rind around a soft pith, pulled apart
# at 0.1 m/s by grips on its first and last 2 mm. Page: docs/examples/stalk_tensile.md; the
# analysis and plot: examples/stalk_tensile.py.
#
# Rind: Timoshenko beam bonds of E = 10 GPa, in the 6-16 GPa Al-Zube et al. (2018, Plant
# Methods 14:11) measured on maize rind; pith and rind-pith bonds 100 times softer and weaker.
# Strengths, Weibull modulus and densities: illustrative.
domain: {lower: [-0.002, -0.006, -0.006], upper: [0.03, 0.006, 0.006]}
gravity: [0, 0, 0]
seed: 3
materials:
  - {name: rind, density: 1000, youngs_modulus: 1.0e10, poisson_ratio: 0.3}
  - {name: pith, density: 1000, youngs_modulus: 1.0e8, poisson_ratio: 0.3}
default_interaction: {restitution: 0.3, friction: 0.5}
particles:
  # 20 mm of a solid stem 6 mm across, spheres of 0.5 mm radius on rings, hexagonally staggered
  # sections (its centres run from x = 0.61 mm to 19.39 mm); outer ring: rind, the rest: pith
  - type: bonded_body
    body: {type: stem, length: 0.02, outer_diameter: 0.006, sphere_radius: 0.0005}
    material: rind
    group_materials: [rind, pith]
fixed:
  - region: {type: box, lower: [-0.002, -0.006, -0.006], upper: [0.0026105, 0.006, 0.006]}
  - region: {type: box, lower: [0.0173895, -0.006, -0.006], upper: [0.03, 0.006, 0.006]}
    velocity: [0.1, 0, 0]
bonds:
  - law: {type: beam, youngs_modulus: 1.0e10, poisson_ratio: 0.3, tensile_strength: 5.0e7,
          shear_strength: 2.5e7, strength_distribution: weibull, strength_spread: 8.0}
    materials: rind
    tolerance: 0.1
  - law: {type: beam, youngs_modulus: 1.0e8, poisson_ratio: 0.3, tensile_strength: 5.0e5,
          shear_strength: 2.5e5, strength_distribution: weibull, strength_spread: 8.0}
    materials: pith
    tolerance: 0.1
  - law: {type: beam, youngs_modulus: 1.0e8, poisson_ratio: 0.3, tensile_strength: 5.0e5,
          shear_strength: 2.5e5, strength_distribution: weibull, strength_spread: 8.0}
    materials: [rind, pith]
    tolerance: 0.1
bond_damping: {mass_damping: 2.0e4}  # 1/s: a quasi-static pull
run: {until: 0.00296}  # 2 % strain of the 14.8 mm gauge length
outputs:
  - {type: series_csv, every: 1.5e-5}
  - {type: particles_vtk, every: 3.0e-4}
  - {type: bonds_vtk, every: 3.0e-4}
