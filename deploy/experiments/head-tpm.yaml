# Active vision head (seed 000) driven by HyDrA's trapezoidal-profile motion controller, with the
# proportional controller as a second baseline. The walking skeleton's end-to-end experiment:
# every service runs as its own process and talks DDS.
name: head-tpm
seed: 1
train:
  scenario: head/swing
  behaviour: tpm          # acting policy of the training episodes (experience for learners)
  episodes: 8
  episodes_per_batch: 2
eval:
  scenarios: [head/swing, head/static]
  policies: [tpm, proportional]
  episodes: 6
  repeats: 1
services:
  simulators: 2
  slots: 2
scenarios:
  head/swing:
    episode_s: 12
    pendulum: {length_m: 1.6, distance_m: 0.64, amplitude_min_deg: 4, amplitude_max_deg: 8}
    reward: {smooth_joint: 0.1, position: 1.0, target_velocity: 0.3}
  head/static:
    episode_s: 12
    hand: {hold_s: 2.5, bearings_deg: [-10, 8, -4, 10, -8, 3]}
    reward: {smooth_joint: 0.1, position: 1.0, target_velocity: 0.3}
