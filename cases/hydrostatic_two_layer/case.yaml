# Saturated hydrostatics over two porous layers (issue 4, benchmarks.md §5.1 with a porous-porous
# interface): still water of depth H = 0.6 m over a gravel layer n = 0.41 (0.2 <= y <= 0.4 m) on a
# coarse layer n = 0.8 (0 <= y <= 0.2 m) in a 1 m wide tank. Exact: u = 0, p = rho g (H - y),
# continuous across both interfaces. Each layer is thicker than 4h (h = 0.0375 m), so it has a
# plateau where phi = n.
name: hydrostatic_two_layer
description: still water H = 0.6 m over n = 0.41 (0.2-0.4 m) over n = 0.8 (0-0.2 m)

fluid: {density: 1000.0, kinematic_viscosity: 1.0e-6}
gravity: [0.0, -9.81]

domain:
  min: [-0.2, -0.2]
  max: [1.2, 1.1]

materials:
  gravel:
    porosity: 0.41
    d50: 0.035
  coarse:
    porosity: 0.8
    d50: 0.1

regions:
  water:
    kind: fluid
    polygon: [[0.0, 0.0], [1.0, 0.0], [1.0, 0.6], [0.0, 0.6]]
  upper:
    kind: porous
    material: gravel
    polygon: [[0.0, 0.2], [1.0, 0.2], [1.0, 0.4], [0.0, 0.4]]
  lower:
    kind: porous
    material: coarse
    polygon: [[0.0, 0.0], [1.0, 0.0], [1.0, 0.2], [0.0, 0.2]]

walls:
  tank:   # left wall down, floor, right wall up: the fluid is on the left throughout
    polyline: [[0.0, 0.9], [0.0, 0.0], [1.0, 0.0], [1.0, 0.9]]

probes:
  points:     # above the gravel, at the fluid-gravel face, inside the gravel, at the gravel-coarse face, inside the coarse layer
    y050: [0.5, 0.50]
    y040: [0.5, 0.40]
    y030: [0.5, 0.30]
    y020: [0.5, 0.20]
    y010: [0.5, 0.10]
    y002: [0.5, 0.02]
  stations:
    surface: 0.5

isph:
  particle_spacing: 0.02
  end_time: 10.0
  output_interval: 0.5
