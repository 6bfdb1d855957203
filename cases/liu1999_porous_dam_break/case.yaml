# Dam break through a porous dam: Liu, Lin, Chang & Sakakiyama (1999), geometry as in
# benchmarks.md §3.2 (from the InterFlowers/porousInterIsoFoam tutorial built on the Liu data).
# Compared with the digitised free-surface profiles in ../shared/data/liu1999 (benchmarks.md §3.6).
name: liu1999_porous_dam_break
description: Liu et al. (1999) dam break through a porous dam (n = 0.49, d50 = 15.9 mm)

fluid: {density: 1000.0, kinematic_viscosity: 1.0e-6}
gravity: [0.0, -9.81]

domain:
  min: [-0.05, -0.05]
  max: [0.95, 0.6]

materials:
  crushed_rock:
    porosity: 0.49
    d50: 0.0159

regions:
  column:
    kind: fluid
    polygon: [[0.0, 0.0], [0.281, 0.0], [0.281, 0.24], [0.0, 0.24]]
  tailwater:   # still-water layer downstream, also under and through the dam
    kind: fluid
    polygon: [[0.281, 0.0], [0.892, 0.0], [0.892, 0.022], [0.281, 0.022]]
  dam:         # modelled height 0.30 m; never overtopped (benchmarks.md §3.2)
    kind: porous
    material: crushed_rock
    polygon: [[0.30, 0.0], [0.59, 0.0], [0.59, 0.30], [0.30, 0.30]]

walls:
  tank:
    polyline: [[0.0, 0.5], [0.0, 0.0], [0.892, 0.0], [0.892, 0.5]]

probes:
  points:
    bed_centre: [0.445, 0.0]
  stations:     # the interpolated-profile columns of benchmarks.md §3.4; x0445 is the gauge
    x0050: 0.05
    x0150: 0.15
    x0250: 0.25
    x0350: 0.35
    x0400: 0.40
    x0445: 0.445
    x0500: 0.50
    x0550: 0.55
    x0650: 0.65
    x0750: 0.75
    x0850: 0.85

measured:       # the digitised free surface (data/README.md), scored by `isph compare` (benchmarks.md §3.6)
  profiles:
    t00: {time: 0.0, file: data/liu1999_t0.0.dat}
    t02: {time: 0.2, file: data/liu1999_t0.2.dat}
    t04: {time: 0.4, file: data/liu1999_t0.4.dat}
    t06: {time: 0.6, file: data/liu1999_t0.6.dat}
    t08: {time: 0.8, file: data/liu1999_t0.8.dat}
    t10: {time: 1.0, file: data/liu1999_t1.0.dat}
    t12: {time: 1.2, file: data/liu1999_t1.2.dat}
    t14: {time: 1.4, file: data/liu1999_t1.4.dat}
    t16: {time: 1.6, file: data/liu1999_t1.6.dat}
    t18: {time: 1.8, file: data/liu1999_t1.8.dat}
    t20: {time: 2.0, file: data/liu1999_t2.0.dat}
    t22: {time: 2.2, file: data/liu1999_t2.2.dat}
  gauge: x0445  # the dam centre, against the profile-derived values of benchmarks.md §3.5
  score_from: 0.4
  score_to: 2.2
  rms_target: 0.01

isph:
  particle_spacing: 0.005
  dt_max: 8.0e-4
  end_time: 2.2
  output_interval: 0.1
  probe_interval: 0.01
