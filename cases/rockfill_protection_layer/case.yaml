# Rockfill dam with a coarse toe protection layer: Moran (2013) / Larese et al. (2015), as read in
# benchmarks.md §2. The dam geometry is NOT published in the available text: this is the
# placeholder of benchmarks.md §2.2 (base 1.32 m, crest 0.2 m, H = 0.60 m; protection layer
# x >= x_toe - 0.40 m, z <= 0.15 m) for exercising the solvers only, not for comparison with data.
name: rockfill_protection_layer
description: fine-gravel dam with a coarse toe protection layer, q = 15.9 l/s/m (placeholder geometry)

fluid: {density: 1000.0, kinematic_viscosity: 1.0e-6}
gravity: [0.0, -9.81]

domain:
  min: [-0.3, -0.3]
  max: [3.3, 1.0]

materials:
  fine_gravel:
    porosity: 0.41
    d50: 0.0126
  coarse_gravel:
    porosity: 0.41
    d50: 0.0350

regions:
  body:
    kind: porous
    material: fine_gravel
    polygon: [[1.0, 0.0], [1.92, 0.0], [1.92, 0.15], [2.18, 0.15], [1.76, 0.6], [1.56, 0.6]]
  protection:
    kind: porous
    material: coarse_gravel
    polygon: [[1.92, 0.0], [2.32, 0.0], [2.18, 0.15], [1.92, 0.15]]

walls:
  floor:
    polyline: [[-0.2, 0.0], [3.0, 0.0]]
  left:
    polyline: [[0.0, 0.9], [0.0, 0.16]]

boundaries:
  inflow:
    segment: [[0.0, 0.16], [0.0, 0.0]]
    unit_discharge: 0.0159     # text value; the Fig. 9 caption says 0.0156 (benchmarks.md §2.1)
  outflow:
    x: 3.0
  tailwater_level: 0.0

probes:
  points:
    P1: [1.2, 0.0]
    P2: [1.5, 0.0]
    P3: [1.8, 0.0]
    P4: [2.1, 0.0]
  stations:
    reservoir: 0.5

isph:
  particle_spacing: 0.02
  end_time: 500.0
  output_interval: 5.0
  probe_interval: 0.1
  # Steady seepage compresses the water in the pores (ECS is dynamic and fades as the flow
  # settles): 4–8 % after 100 s without this term, and the heads 2–5 % of H1 low
  # (docs/validation.md §6.6). γ = 0.01 keeps Γ/Γ_lat at 1.
  schemes:
    density_relaxation: 0.01

reference:
  mesh_size: 0.03
