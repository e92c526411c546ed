# Seed 000: the active head learns to pursue by WFNN Q-learning, trained on static targets only
# (the static-trained controller), then evaluated with learning off on both scenarios beside
# the TPM and proportional baselines (the 2x2 study, with the other experiment of the pair).
# A one-frame actuation delay gives the lag the real head has.
name: head-static-wfnn
seed: 1
train:
  scenario: head/static
  behaviour: wfnn
  episodes: 80            # 80 x 90 steps = 7200 steps (8 minutes at 15 Hz)
  episodes_per_batch: 4
  sync_replay: true       # replay between batches: a seed gives one run, as the in-process study
eval:
  scenarios: [head/swing, head/static]
  policies: [wfnn, tpm, proportional]
  episodes: 6
  repeats: 1
  every: 8                # evaluate the checkpoint on the training scenario every 8 episodes
services:
  simulators: 2
  slots: 2
learner:
  # Replay updates per received transition. The seed's replay ran beside 15 Hz control, with
  # time for thousands of updates per step; 300 (about 4 us each here) lets the Q function settle
  # between batches. Against 10 at learning rate 0.01 (docs/results/head-wfnn.md, seeds 1-6) it
  # lowers the swing-trained lag from 0.178 to 0.116 s, below the static-trained controllers' 0.205 s as in
  # the seed, and every swing-trained controller's probe is closer to the pendulum model.
  replay_ratio: 300
  min_replay: 200
  wfnn: {wires: 9, hidden: 30, learning_rate: 0.003, gamma: 0.9, smoothing: 0.01,
         update: q, exploration_std: 0.3}
scenarios:
  head/swing:
    episode_s: 6
    action_delay_steps: 1
    pendulum: {length_m: 1.6, distance_m: 0.64, amplitude_min_deg: 4, amplitude_max_deg: 8}
    reward: {smooth_joint: 0.1, position: 1.0, target_velocity: 0.3}
  head/static:
    episode_s: 6
    action_delay_steps: 1
    hand: {hold_s: 2.0, bearings_deg: [-10, 8, -4, 10, -8, 3]}
    reward: {smooth_joint: 0.1, position: 1.0, target_velocity: 0.3}
