# Discharge of a flat-bottomed hopper, all in a case file (the Python version with a sweep over
# orifices and the Beverloo fit: examples/hopper_discharge.py, docs/examples/hopper_discharge.md).
#
# A cylindrical silo of 70 mm inner diameter with a flat floor and a central 22 mm orifice (a
# triangle mesh from granum.walls.parts) is filled by a factory with about 2,000 glass beads of
# 4 mm while a gate plate closes the orifice. At t = 0.5 s the gate slides away at 1 m/s and an
# outlet below the hopper deletes the beads that fall out, counting their mass. The discharge
# rate, the slope of mass_in_domain in series.csv from t = 0.7 s (outlet.history in Python), is
# 0.080 kg/s; Beverloo's law with the C = 0.588, k = 1.55 and bulk density 1475 kg/m^3 of
# examples/beverloo.py gives 0.085 kg/s. About 30 s on one thread.
#
# Glass beads: density 2500 kg/m^3, Poisson ratio 0.3; Young's modulus scaled down to 10 MPa
# (flow rates of stiff grains do not depend on it in this range, and the time step stays large).
domain: {lower: [-0.05, -0.05, 0.0], upper: [0.05, 0.05, 0.135]}
contact: {normal: hertz, tangential: mindlin, rolling: epsd}
seed: 1961
materials:
  - {name: glass, density: 2500.0, youngs_modulus: 1.0e+7, poisson_ratio: 0.3}
  - {name: steel, density: 7850.0, youngs_modulus: 2.0e+11, poisson_ratio: 0.3}
interactions:
  - {first: glass, second: glass, restitution: 0.5, friction: 0.4, rolling_friction: 0.02}
  - {first: glass, second: steel, restitution: 0.5, friction: 0.3, rolling_friction: 0.02}
walls:
  # floor at z = 30 mm with the orifice, wall up to z = 130 mm
  - type: mesh
    mesh: {type: flat_bottom_hopper, diameter: 0.07, height: 0.1, orifice_diameter: 0.022,
           center: [0.0, 0.0, 0.03], segments: 64}
    material: steel
    label: hopper
  # the gate under the orifice, pulled away along +x from t = 0.5 s to 0.55 s
  - type: mesh
    mesh: {type: rectangle, center: [0.0, 0.0, 0.0295], normal: [0.0, 0.0, 1.0],
           size: [0.032, 0.032]}
    material: steel
    label: gate
    motion: {type: translation, velocity: [1.0, 0.0, 0.0], start: 0.5, stop: 0.55}
factories:
  # beads rain into the silo from its upper part for 0.4 s
  - region: {type: cylinder, base: [0.0, 0.0, 0.09], axis: [0.0, 0.0, 1.0], radius: 0.03,
             height: 0.03}
    material: glass
    radius: {type: uniform, low: 1.9e-3, high: 2.1e-3}
    rate: 5000.0
    total: 2000
    interval: 0.005
    velocity: [0.0, 0.0, -0.5]
outlets:
  # a sink under the hopper: everything that has fallen through the orifice
  - region: {type: box, lower: [-0.05, -0.05, 0.0], upper: [0.05, 0.05, 0.012]}
    interval: 0.002
run: {until: 1.2}
outputs:
  - {type: particles_vtk, every: 0.02}
  - {type: walls_vtk, every: 0.02}
  - {type: series_csv, every: 0.005}
  - {type: checkpoint, every: 0.25}
