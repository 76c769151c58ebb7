# Soybeans poured into a steel box and settling: granum's default demo (`make demo`).
#
# Soybean parameters after Boac, Casada, Maghirang & Harner (2010), "Material and interaction
# properties of selected grains and oilseeds for modeling discrete particles", Trans. ASABE
# 53(4):1201-1216: a single-sphere soybean with particle density about 1200 kg/m^3, Poisson
# ratio 0.25, restitution 0.6, static friction 0.45 soybean-soybean and 0.30 soybean-steel,
# rolling friction 0.05, normally distributed size. Boac et al. calibrated a particle shear
# modulus of 1.04 MPa; this case uses E = 2.6e7 Pa (G = 10.4 MPa), a scaled stiffness ten
# times theirs (bulk behaviour of grains is insensitive to stiffness in this range, and the
# Rayleigh time step stays large). Bean radius 3.3 mm +- 0.15 mm (diameter about 6.6 mm).
# The rolling friction acts through the elastic-plastic spring-dashpot rolling law (epsd, Ai et
# al. 2011), as in the angle-of-repose validation (examples/_common.py): without a rolling law
# it would have no effect, and granum refuses it.
domain: {lower: [0.0, 0.0, 0.0], upper: [0.1, 0.1, 0.3]}
gravity: [0.0, 0.0, -9.81]
contact: {normal: hertz, tangential: mindlin, rolling: epsd}
seed: 2010
materials:
  - {name: soybean, density: 1200.0, youngs_modulus: 2.6e+7, poisson_ratio: 0.25}
  - {name: steel, density: 7850.0, youngs_modulus: 2.0e+11, poisson_ratio: 0.3}
interactions:
  - {first: soybean, second: soybean, restitution: 0.6, friction: 0.45, rolling_friction: 0.05}
  - {first: soybean, second: steel, restitution: 0.6, friction: 0.30, rolling_friction: 0.05}
walls:
  - {type: box, lower: [0.0, 0.0, 0.0], upper: [0.1, 0.1, 0.3], material: steel, open_top: true}
particles:
  # poured: a random cloud at the top of the box, falling onto the floor
  - type: random
    lower: [0.004, 0.004, 0.10]
    upper: [0.096, 0.096, 0.295]
    count: 2000
    radius: {type: normal, mean: 3.3e-3, std: 0.15e-3}
    material: soybean
run: {until: 0.6}
outputs:
  - {type: particles_vtk, every: 0.02}
  - {type: walls_vtk, every: 0.1}
  - {type: contacts_vtk, every: 0.3}
  - {type: series_csv, every: 0.005}
  - {type: checkpoint, every: 0.2}
