# The Darcy–Forchheimer column of tests/porous/test_porous_channels.cpp (benchmarks.md §5.3) as a
# case file for the regression driver: a fully periodic box of gravel (n = 0.41, d50 = 0.03504 m),
# driven by a body force G = 0.981 m/s² along x.
name: forchheimer_column
fluid: {density: 1000, kinematic_viscosity: 1.0e-6}
gravity: [0.981, 0]
domain: {min: [0, 0], max: [0.5, 0.26], periodic_x: true, periodic_y: true}
materials: {gravel: {porosity: 0.41, d50: 0.03504, resistance: {closure: ergun, beta: 1.75}}}
regions:
  water: {kind: fluid, polygon: [[0, 0], [0.5, 0], [0.5, 0.26], [0, 0.26]]}
  medium: {kind: porous, material: gravel, polygon: [[0, 0], [0.5, 0], [0.5, 0.26], [0, 0.26]]}
isph: {particle_spacing: 0.02, end_time: 10, dt_max: 5.0e-4, ppe: {tolerance: 1.0e-10}}
