# A small cylindrical bin of soybeans: beans start on a jittered lattice inside a steel
# cylinder and settle onto the floor. The cylinder's vertical load (series.csv,
# wall1_cylinder_force_z) is the part of the beans' weight carried by wall friction, the effect
# Janssen (1895) described for silos; the floor (wall0_plane_force_z) carries the rest.
#
# Soybean properties as in soybean_box.yaml (after Boac et al. 2010, Trans. ASABE
# 53(4):1201-1216; stiffness scaled, see there).
# Rolling friction acts through the epsd rolling law, as in soybean_box.yaml.
domain: {lower: [0.0, 0.0, 0.0], upper: [0.1, 0.1, 0.25]}
contact: {normal: hertz, tangential: mindlin, rolling: epsd}
seed: 1895
materials:
  - {name: soybean, density: 1200.0, youngs_modulus: 2.6e+7, poisson_ratio: 0.25}
  - {name: steel, density: 7850.0, youngs_modulus: 2.0e+11, poisson_ratio: 0.3}
interactions:
  - {first: soybean, second: soybean, restitution: 0.6, friction: 0.45, rolling_friction: 0.05}
  - {first: soybean, second: steel, restitution: 0.6, friction: 0.30, rolling_friction: 0.05}
walls:
  - {type: plane, point: [0.0, 0.0, 0.0], normal: [0.0, 0.0, 1.0], material: steel}
  - type: cylinder
    base: [0.05, 0.05, 0.0]
    axis: [0.0, 0.0, 1.0]
    radius: 0.049
    length: 0.25
    material: steel
particles:
  # the square inscribed in the cylinder, one bean per 8 mm lattice cell
  - type: lattice
    lower: [0.0165, 0.0165, 0.005]
    upper: [0.0835, 0.0835, 0.2]
    spacing: 0.008
    jitter: 0.5
    radius: {type: normal, mean: 3.3e-3, std: 0.15e-3}
    material: soybean
run: {until: 0.4}
outputs:
  - {type: particles_vtk, every: 0.02}
  - {type: walls_vtk, every: 0.4}
  - {type: series_csv, every: 0.005}
  - {type: checkpoint, every: 0.2}
