# Two soybeans dropped onto a steel plate: one falling straight at 1 m/s, one falling and
# spinning. The rebound speed over the impact speed of the first is the coefficient of
# restitution the interaction sets (0.6; Hertz damping maps it closely, not exactly: see
# granum/models/contact/hertz.py). A quick check of the contact law and of a case with
# explicit particles.
#
# Soybean properties as in soybean_box.yaml (after Boac et al. 2010, Trans. ASABE
# 53(4):1201-1216; stiffness scaled, see there).
domain: {lower: [-0.02, -0.02, 0.0], upper: [0.02, 0.02, 0.03]}
seed: 7
materials:
  - {name: soybean, density: 1200.0, youngs_modulus: 2.6e+7, poisson_ratio: 0.25}
  - {name: steel, density: 7850.0, youngs_modulus: 2.0e+11, poisson_ratio: 0.3}
interactions:
  # no rolling friction: the case has no rolling law (an impact needs none), and a value no
  # law reads is refused
  - {first: soybean, second: steel, restitution: 0.6, friction: 0.30}
walls:
  - {type: plane, point: [0.0, 0.0, 0.0], normal: [0.0, 0.0, 1.0], material: steel}
particles:
  - type: explicit
    position: [[-0.008, 0.0, 0.005], [0.008, 0.0, 0.005]]
    radius: 3.3e-3
    material: soybean
    velocity: [[0.0, 0.0, -1.0], [0.0, 0.0, -1.0]]
    angular_velocity: [[0.0, 0.0, 0.0], [0.0, 200.0, 0.0]]
run: {until: 0.01}
outputs:
  - {type: particles_vtk, every: 0.0005}
  - {type: series_csv, every_steps: 10}
