# A2C for PamArm, both control modes.
# Keys: constructor arguments of stable_baselines3.A2C, or baselines.train.TRAIN_KEYS.
PamArmRandom-v0-valves: &a2c
  n_envs: 64
  n_timesteps: 10000000
  policy: MlpPolicy
  normalize: {norm_obs: true, norm_reward: true}
  n_steps: 16
  gamma: 0.98
  gae_lambda: 0.95
  learning_rate: 7.0e-4
  ent_coef: 0.0
  vf_coef: 0.5
  max_grad_norm: 0.5
  use_rms_prop: true
  normalize_advantage: true
  policy_kwargs: {net_arch: {pi: [64, 64], vf: [64, 64]}, activation_fn: tanh}
  eval_freq: 250000
  checkpoint_freq: 1000000
  n_eval_episodes: 20
PamArmRandom-v0-pressure:
  <<: *a2c
PamArm-v0-valves:
  <<: *a2c
PamArm-v0-pressure:
  <<: *a2c
