# Rapid seepage through a rockfill dam: Larese et al. (2012), as read in benchmarks.md §1.
# Geometry: the provisional placement of benchmarks.md §1.2 (dam height inferred from the 2.64 m
# base, 0.2 m crest and 1.5H:1V slopes). Flume width B = 1 m is a documented assumption (§1.3).
name: rockfill_dam
description: Larese et al. (2012) rockfill dam, Q = 25.46 l/s (q = 0.02546 m^2/s at B = 1 m), empty reservoir at t = 0

fluid:
  density: 1000.0
  kinematic_viscosity: 1.0e-6
gravity: [0.0, -9.81]

domain:
  min: [-0.3, -0.3]
  max: [6.1, 1.2]

materials:
  gravel:
    porosity: 0.41
    d50: 0.03504
    resistance: {closure: ergun, alpha: 150, beta: 1.75}

regions:
  dam:
    kind: porous
    material: gravel
    polygon: [[2.205, 0.0], [4.845, 0.0], [3.625, 0.8133], [3.425, 0.8133]]

# Walls are given with the fluid on their left. The floor runs under the inflow buffer and ends
# in a free overfall at x = 5.845 m; the left wall leaves the inlet opening below 0.16 m.
walls:
  floor:
    polyline: [[-0.2, 0.0], [5.845, 0.0]]
  left:
    polyline: [[0.0, 1.0], [0.0, 0.16]]

boundaries:
  inflow:
    segment: [[0.0, 0.16], [0.0, 0.0]]   # submerged inlet window, H_in = 0.16 m (benchmarks.md §1.4)
    unit_discharge: 0.02546
  outflow:
    x: 5.845
  tailwater_level: 0.0                   # free outfall (not published; benchmarks.md §1.4)

probes:
  points:                                # transducers on the floor (benchmarks.md §1.1)
    P1: [2.75, 0.0]
    P2: [3.25, 0.0]
    P3: [3.75, 0.0]
    P4: [4.30, 0.0]
  stations:
    reservoir: 1.0                       # upstream level H1
    crest: 3.525

isph:
  particle_spacing: 0.02
  cfl: 0.2
  dt_max: 2.0e-3
  end_time: 500.0
  output_interval: 5.0
  probe_interval: 0.1
  # Steady seepage compresses the water in the pores (ECS is dynamic and fades as the flow
  # settles): 4–8 % after 100 s without this term, and the heads 2–5 % of H1 low
  # (docs/validation.md §6.6). γ = 0.01 keeps Γ/Γ_lat at 1.
  schemes:
    density_relaxation: 0.01

reference:
  degree: 2
  mesh_size: 0.05
