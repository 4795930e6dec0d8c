# Speed against accuracy on the flip bucket, nightly: h0/l0 = 8, 12 and 20, Courant 0.1 and 0.2,
# the modified and the original algorithm, and at h0/l0 = 20 the AMG-CG solver and a tolerance of
# 1e-4, and the source's density weight gamma = 0.05 and 0.1 at each resolution. 20 runs, about 60 min of
# one core (each h0/l0 = 20 run some 4-6 min). The quick subset is flip_bucket_quick.yaml; the
# metrics are verification/campaigns/metrics/flip_bucket.yaml.
name: tradeoff_flip_bucket
description: Flip bucket, h_PM against the centripetal estimate, h0/l0 = 8-20, Courant, algorithm, solver.
scene: scenes/flip_bucket.yaml
tier: nightly
unstable_is_a_result: true          # a setting that blows up (named) is a finding of the trade
set:
  # The points were first measured with the solver's default density weight 0.01 and a lattice
  # inflow (README.md), and keep both; the scene's own gamma = 0.1 and inflow jitter 0.1 l0
  # (scenes/flip_bucket.yaml) are points of their own below.
  numerics.source.gamma: 0.01
  boundaries.inflow.jitter: 0.0
  output.frame_interval: 10.0       # s: no frames but the first and last
  output.probe_interval: 0.001      # s: about every second step at h0/l0 = 8 (the invert head is noisy)
grid:
  numerics.l0:
    - {value: 0.005, label: n8}
    - {value: 0.0033333333, label: n12}
    - {value: 0.002, label: n20}
  numerics.courant:
    - {value: 0.1, label: C0.1}
    - {value: 0.2, label: C0.2}
  numerics.algorithm:
    - {value: modified, label: mod}
    - {value: original, label: orig}
points:
  - {id: n20_C0.1_mod_amg, set: {numerics.l0: 0.002, numerics.courant: 0.1, numerics.algorithm: modified, numerics.solver.type: amg_cg}}
  - {id: n20_C0.1_mod_tol1e-4, set: {numerics.l0: 0.002, numerics.courant: 0.1, numerics.algorithm: modified, numerics.solver.tolerance: 1.0e-4}}
  # the mixed source's density term 5x stronger: the approach stream keeps its speed (flip-bucket README)
  - {id: n8_C0.1_mod_gamma0.05, set: {numerics.l0: 0.005, numerics.courant: 0.1, numerics.algorithm: modified, numerics.source.gamma: 0.05}}
  - {id: n12_C0.1_mod_gamma0.05, set: {numerics.l0: 0.0033333333, numerics.courant: 0.1, numerics.algorithm: modified, numerics.source.gamma: 0.05}}
  - {id: n20_C0.1_mod_gamma0.05, set: {numerics.l0: 0.002, numerics.courant: 0.1, numerics.algorithm: modified, numerics.source.gamma: 0.05}}
  # the scene's own weight, 10x the default (scenes/flip_bucket.yaml)
  - {id: n8_C0.1_mod_gamma0.1, set: {numerics.l0: 0.005, numerics.courant: 0.1, numerics.algorithm: modified, numerics.source.gamma: 0.1}}
  - {id: n12_C0.1_mod_gamma0.1, set: {numerics.l0: 0.0033333333, numerics.courant: 0.1, numerics.algorithm: modified, numerics.source.gamma: 0.1}}
  - {id: n20_C0.1_mod_gamma0.1, set: {numerics.l0: 0.002, numerics.courant: 0.1, numerics.algorithm: modified, numerics.source.gamma: 0.1}}
  # the scene's own settings: gamma 0.1 and the inflow jittered by 0.1 l0 (scenes/flip_bucket.yaml)
  - {id: n8_C0.1_mod_gamma0.1_jitter0.1, set: {numerics.l0: 0.005, numerics.courant: 0.1, numerics.algorithm: modified, numerics.source.gamma: 0.1, boundaries.inflow.jitter: 0.1}}
  - {id: n20_C0.1_mod_gamma0.1_jitter0.1, set: {numerics.l0: 0.002, numerics.courant: 0.1, numerics.algorithm: modified, numerics.source.gamma: 0.1, boundaries.inflow.jitter: 0.1}}
include: [verification/campaigns/metrics/flip_bucket.yaml]   # the invert metrics, defined once
metrics:
  - {use: h_pm_error_centripetal}
  - {use: h_pm_over_h0}
  - {use: h_pm_error_heller}
  - {use: invert_oscillation_over_h0}
  - {use: steps}
  - {use: ppe_iterations_mean}
  - {use: wall_time_s}
