# Three independent master/slave pairs in one experiment (README "Many pairs"):
#   launch_scripts/run.sh config/pairs/three_pairs.yaml [--set dds.domain=N]
# The keys outside `pairs` are the base config of every pair; a key not given anywhere takes the
# loader's default, Case 1 of the thesis (config/case1_sine.yaml). Each pair's keys override the
# base in the same nested form (maps merge, other values replace). Each pair gets its own shaper,
# slave and master on its own topic prefix; the pairs share the DDS domain.
run:
  name: three_pairs
  duration_s: 30
  window_s: 10
channel:
  forward: {process: smooth, max_s: 0.5}
  backward: {process: smooth, max_s: 0.5}

pairs:
  - name: a                      # the base delays, seed 1
    dds: {topic_prefix: pair_a}
    run: {seed: 1}
  - name: b                      # the same delay process as a, another seed: other delays
    dds: {topic_prefix: pair_b}
    run: {seed: 2}
  - name: c                      # a constant 0.2 s forward and 0-0.3 s uniform backward delay
    dds: {topic_prefix: pair_c}
    run: {seed: 3}
    channel:
      forward: {process: constant, value_s: 0.2}
      backward: {process: uniform, min_s: 0.0, max_s: 0.3}
