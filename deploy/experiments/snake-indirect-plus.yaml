# Seed 002: a planar snake robot learns, by PPO, to follow a red target seen by its 32x32 camera.
# The thesis's own proposal (§6): the indirect agent also controls the gait's frequency
# and amplitude (offsets from Table 3.1's gait, see snake_config.hpp).
# Training: 550 PPO iterations of 2048 steps on the training track (§5.1); evaluation on the
# training and evaluation tracks (§5.2), success rates over repeats (§5.4). The thesis evaluates
# 1000 episodes x 5 repeats: `--set eval.episodes=1000` does that (about 1 h per track here).
# Shorter runs: `--set ppo.iterations=N`.
name: snake-indirect-plus
seed: 1
train:
  scenario: snake/train
  behaviour: ppo
ppo:                      # Table 5.1 (Baselines PPO1 defaults, MlpPolicy 2 x 64 tanh)
  iterations: 550
  timesteps_per_batch: 2048
  clip_param: 0.2
  entropy_coeff: 0.0
  optim_epochs: 10
  optim_stepsize: 3.0e-4
  optim_batch_size: 64
  gamma: 0.99
  lambda: 0.95
  schedule: linear
  hidden_sizes: [64, 64]
eval:
  scenarios: [snake/train, snake/eval]
  policies: [ppo, gait-steer]
  episodes: 100
  repeats: 5
services:
  simulators: 2
  slots: 2
scenarios:
  snake/train: {mode: indirect-plus}
  snake/eval: {mode: indirect-plus}
