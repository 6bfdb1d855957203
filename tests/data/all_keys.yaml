# Uses every key of the case schema (tests/case/test_schema.cpp): keep it in step with
# coupling/case/schema.cpp and docs/case-format.md.
name: all_keys
description: every key once
dimension: 2
fluid:
  density: 998.2
  kinematic_viscosity: 1.004e-6
gravity: [0.0, -9.81]
domain:
  min: [-0.5, -0.5]
  max: [3.0, 1.5]
  periodic_x: false
  periodic_y: false
materials:
  gravel:
    porosity: 0.41
    d50: 0.035
    resistance:
      closure: kozeny_carman
      alpha: 200
      beta: 1.8
regions:
  water:
    kind: fluid
    polygon: [[0.2, 0.0], [1.0, 0.0], [1.0, 0.5], [0.2, 0.5]]
  dam:
    kind: porous
    material: gravel
    polygon: [[1.0, 0.0], [2.0, 0.0], [1.5, 0.5]]
  block:
    kind: wall
    polygon: [[2.2, 0.0], [2.6, 0.0], [2.6, 0.3], [2.2, 0.3]]
    layers: 5
    slip: free_slip
walls:
  floor:
    polyline: [[-0.2, 0.0], [2.8, 0.0]]
    layers: 4
    fluid_side: left
    slip: no_slip
boundaries:
  inflow:
    segment: [[0.0, 0.16], [0.0, 0.0]]
    unit_discharge: 0.01
    max_velocity: 0.4
    layers: 4
  outflow:
    x: 2.8
  reservoir_level: 0.4
  tailwater_level: 0.05
probes:
  points:
    P1: [1.5, 0.0]
  stations:
    S1: 0.5
measured:
  profiles:
    early: {time: 0.5, file: data/early.dat}
  gauge: S1
  score_from: 0.2
  score_to: 1.0
  rms_target: 0.02
isph:
  particle_spacing: 0.02
  skeleton_spacing: 0.02
  smoothing_ratio: 1.2
  lattice_origin: [0.0, 0.0]
  neighbour_skin: 0.15
  reorder_interval: 10
  divergence_check_interval: 5
  cfl: 0.25
  dt_max: 1.0e-3
  end_time: 2.0
  output_interval: 0.1
  checkpoint_interval: 1.0
  probe_interval: 0.01
  volume_variation: true
  viscous_form: plain
  skeleton_sums: direct
  initial_state: regions
  steady_state: {window: 2.0, tolerance: 2.0e-3, discharge_tolerance: 0.02, stop: false}
  schemes: {HS: true, HL: true, ECS: true, GC: true, DS: false, density_relaxation: 0.02}
  hl_normalisation: lattice
  gc_min_eigenvalue: 0.25
  ds: {alpha: 0.8, relaxation: 0.5}
  free_surface:
    dirichlet: zero
    eigenvalue_threshold: 0.7
    shepard_threshold: 0.97
    isolated_threshold: 0.15
    band_eigenvalue: 0.85
  ppe:
    solver: bicgstab
    preconditioner: jacobi
    tolerance: 1.0e-9
    max_iterations: 500
    consistency_correction: false
    amg_rebuild_factor: 2.0
reference:
  degree: 1
  mesh_size: 0.04
  global_refinements: 1
  adaptive_cycles: 3
  tolerance: 1.0e-9
  max_iterations: 50
  epsilon_start: 1.0e-2
  epsilon_end: 1.0e-5
  delta_start: 0.1
  delta_end: 0.02
  ramp: linear_below
  continuation_steps: 3
  active_set_c0: 20
  max_active_set_iterations: 40
  refine_fraction: 0.25
  porosity: particle_kernel
  discharge_tolerance: 1.0e-5
