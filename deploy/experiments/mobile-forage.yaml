# Seed 001 §5-6: foraging, both behaviours learned side by side in one WFNN team (learner
# wfnn-team). Target pursuit dominates wandering while a target is tracked (Fig. 3: the servo
# member acts while the observation's `tracking` value is on, wandering otherwise); every member
# learns from every step through its own reward view (servoing from the wandering steps in which
# a target was tracked, wandering from the servoing steps): `--set
# learner.team.share_experience=false` is the variant without sharing. Evaluated during training
# on mobile/servo (targets anywhere in view), at the end on all three scenarios beside the
# hard-wired behaviours.
name: mobile-forage
seed: 1
train:
  scenario: mobile/forage
  behaviour: wfnn-team
  episodes: 16            # 16 x 1200 steps (120 s each at 10 Hz): 32 minutes of foraging
  episodes_per_batch: 4
  sync_replay: true
eval:
  scenarios: [mobile/servo, mobile/wander, mobile/forage]
  policies: [wfnn-team, hardwired]
  episodes: 10
  repeats: 1
  every: 4
  curve_scenario: mobile/servo
services:
  simulators: 2
  slots: 2
learner:
  replay_ratio: 20
  min_replay: 200
  wfnn: {wires: 9, hidden: 30, learning_rate: 0.003, gamma: 0.9, smoothing: 0.01,
         update: advantage, advantage_k_per_second: 3.0, exploration_std: 0.3}
  team:
    share_experience: true
    members:
      # Table 2, with mobile-servo.yaml's settings (run L of docs/results/mobile.md).
      servo: {acts_while: tracking, reward: servo, inputs: [x, y, dx, dy, t, r], replay_ratio: 100,
              gamma: 0.8, learning_rate: 0.0001, target_sync_every: 1000}
      # Table 1, with mobile-wander.yaml's settings.
      wander:
        reward: wander
        gamma: 0.95
        inputs: [C0_0, C0_1, C0_2, C0_3, C0_4, C0_5, C0_6, C1_0, C1_1, C1_2, C1_3, C1_4, C1_5,
                 C1_6, C2_0, C2_1, C2_2, C2_3, C2_4, C2_5, C2_6, C3_0, C3_1, C3_2, C3_3, C3_4,
                 C3_5, C3_6, C4_0, C4_1, C4_2, C4_3, C4_4, C4_5, C4_6, t, r, ts, rs]
