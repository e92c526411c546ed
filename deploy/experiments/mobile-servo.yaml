# Seed 001 §5: the mobile robot learns visual servoing by WFNN with advantage learning, from
# targets placed anywhere in view (some nearer than the goal position), then is evaluated with
# learning off beside the hard-wired servo (calibrated camera model + PD), with the camera aligned.
# The servo state is Table 2's: x, y, dx, dy, t, r (learner.wfnn.inputs picks them out of the
# robot's shared 44-value observation).
name: mobile-servo
seed: 1
train:
  scenario: mobile/servo
  behaviour: wfnn
  episodes: 60            # 60 x up to 120 steps (12 s each at 10 Hz)
  episodes_per_batch: 4
  sync_replay: true
eval:
  scenarios: [mobile/servo]
  policies: [wfnn, hardwired-servo]
  episodes: 20
  repeats: 1
  every: 12
services:
  simulators: 2
  slots: 2
learner:
  replay_ratio: 100
  min_replay: 200
  wfnn: {wires: 9, hidden: 30, learning_rate: 0.003, gamma: 0.9, smoothing: 0.01,
         update: advantage, advantage_k_per_second: 3.0, exploration_std: 0.3,
         inputs: [x, y, dx, dy, t, r]}
