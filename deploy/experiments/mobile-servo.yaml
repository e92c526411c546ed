# Seed 001 §5: the mobile robot learns visual servoing by WFNN with advantage learning, from
# targets placed anywhere in view (some nearer than the goal position), then is evaluated with
# learning off beside the hard-wired servo (calibrated camera model + PD), with the camera aligned.
# The servo state is Table 2's: x, y, dx, dy, t, r (learner.wfnn.inputs picks them out of the
# robot's shared 44-value observation); its reward and termination are read from that
# observation by the servo view (learner.wfnn.reward: servo). Run L's settings of
# docs/results/mobile.md, trained with Adam and the Huber loss (optimizer: adam, td_error_clip:
# 1), 200 replayed updates per transition and double Q-learning (double_q: the learner network
# picks the next state's wire, the target network values it). The final evaluation runs the
# checkpoint that did best on the held-out episodes of the periodic evaluations, one every 4
# episodes (eval.keep_best). Over seeds 1-10 the final success was 1.0, 0.95, 1.0, 0.85, 0.95,
# 0.65, 0.95, 0.9, 1.0, 1.0 (mean 0.925; 2026-12-25); with 100 updates per transition, no double
# Q-learning and a point every 20 episodes, 0.61.
name: mobile-servo
seed: 1
train:
  scenario: mobile/servo
  behaviour: wfnn
  episodes: 100           # 100 x up to 120 steps (12 s each at 10 Hz)
  episodes_per_batch: 4
  sync_replay: true
eval:
  scenarios: [mobile/servo]
  policies: [wfnn, hardwired-servo]
  episodes: 20
  repeats: 1
  every: 4                # a point every batch of 4 episodes: more checkpoints to choose from
  keep_best: true
services:
  simulators: 2
  slots: 2
learner:
  replay_ratio: 200
  min_replay: 200
  wfnn: {wires: 9, hidden: 30, learning_rate: 0.0001, gamma: 0.8, smoothing: 0.01,
         update: advantage, advantage_k_per_second: 3.0, exploration_std: 0.3,
         target_sync_every: 1000, optimizer: adam, td_error_clip: 1.0, double_q: true,
         reward: servo,
         inputs: [x, y, dx, dy, t, r]}
