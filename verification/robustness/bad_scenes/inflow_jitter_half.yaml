# expect: inflow_jitter_half.yaml:14: boundaries.inflow.jitter: must be in [0, 0.5) (a fraction of l0)
name: gap
geometry:
  walls:
    - name: tank
      tank: {min: [0, 0], max: [0.4, 0.3]}
  fluid:
    - block: {min: [0, 0], max: [0.2, 0.1]}
numerics:
  l0: 0.02
time:
  end: 0.01
boundaries:
  inflow: {x: 0.05, y_min: 0.0, depth: 0.1, velocity: 0.1, jitter: 0.5}
