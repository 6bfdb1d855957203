# The Larese rockfill dam with a toe drain of higher porosity (Peng et al. 2017 set-up), as read in
# benchmarks.md §1.9. The drain geometry is provisional (the paper gives it only in a figure):
# x >= x_toe - 0.60 m and z <= 0.20 m, clipped by the downstream slope; its d50 is assumed equal
# to the main body's. Run n_w2 = 0.41, 0.6, 0.8 with --set materials.drain.porosity=...
name: rockfill_dam_drain
description: Larese rockfill dam with a toe drain, n_w1 = 0.41, n_w2 = 0.8 (provisional drain geometry)

fluid: {density: 1000.0, kinematic_viscosity: 1.0e-6}
gravity: [0.0, -9.81]

domain:
  min: [-0.3, -0.3]
  max: [6.1, 1.2]

materials:
  gravel:
    porosity: 0.41
    d50: 0.03504
  drain:
    porosity: 0.8
    d50: 0.03504

regions:
  body:
    kind: porous
    material: gravel
    polygon: [[2.205, 0.0], [4.245, 0.0], [4.245, 0.2], [4.545, 0.2], [3.625, 0.8133], [3.425, 0.8133]]
  drain:
    kind: porous
    material: drain
    polygon: [[4.245, 0.0], [4.845, 0.0], [4.545, 0.2], [4.245, 0.2]]

walls:
  floor:
    polyline: [[-0.2, 0.0], [5.845, 0.0]]
  left:
    polyline: [[0.0, 1.0], [0.0, 0.16]]

boundaries:
  inflow:
    segment: [[0.0, 0.16], [0.0, 0.0]]
    unit_discharge: 0.02546
  outflow:
    x: 5.845
  tailwater_level: 0.0

probes:
  points:
    P1: [2.75, 0.0]
    P2: [3.25, 0.0]
    P3: [3.75, 0.0]
    P4: [4.30, 0.0]
  stations:
    reservoir: 1.0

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
  mesh_size: 0.05
