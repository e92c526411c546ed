# Seed 001 §4: the mobile robot learns to wander by WFNN with advantage learning: Table 1's state
# (the 35 carpet-grid values, t, r and the smoothed traces ts, rs: 39 values picked by
# learner.wfnn.inputs out of the shared observation), action (T, R), reward -sum(C * row) + t -
# smoothness. The infra-red veto keeps it safe while it learns; vetoes and collisions per minute
# are evaluated beside the hard-wired wander (the longest carpet strip).
name: mobile-wander
seed: 1
train:
  scenario: mobile/wander
  behaviour: wfnn
  episodes: 16            # 16 x 600 steps (60 s each at 10 Hz): 16 minutes of wandering
  episodes_per_batch: 4
  sync_replay: true
eval:
  scenarios: [mobile/wander]
  policies: [wfnn, hardwired-wander]
  episodes: 4
  repeats: 1
  every: 4
services:
  simulators: 2
  slots: 2
learner:
  replay_ratio: 20
  min_replay: 200
  wfnn: {wires: 9, hidden: 30, learning_rate: 0.003, gamma: 0.95, smoothing: 0.01,
         update: advantage, advantage_k_per_second: 3.0, exploration_std: 0.3,
         inputs: [C0_0, C0_1, C0_2, C0_3, C0_4, C0_5, C0_6, C1_0, C1_1, C1_2, C1_3, C1_4, C1_5,
                  C1_6, C2_0, C2_1, C2_2, C2_3, C2_4, C2_5, C2_6, C3_0, C3_1, C3_2, C3_3, C3_4,
                  C3_5, C3_6, C4_0, C4_1, C4_2, C4_3, C4_4, C4_5, C4_6, t, r, ts, rs]}
