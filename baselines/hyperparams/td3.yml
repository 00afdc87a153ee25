# TD3 for PamArm, pressure mode only (TD3 needs a Box action space).
# Keys: constructor arguments of stable_baselines3.TD3, or baselines.train.TRAIN_KEYS.
PamArmRandom-v0-pressure: &td3_pressure
  n_envs: 32
  n_timesteps: 2400000
  policy: MlpPolicy
  normalize: {norm_obs: true, norm_reward: true}
  learning_rate: 1.0e-3
  buffer_size: 500000
  learning_starts: 10000
  batch_size: 256
  tau: 0.005
  gamma: 0.98
  train_freq: 1
  gradient_steps: 1
  policy_delay: 2
  noise_type: normal
  noise_std: 0.1
  policy_kwargs: {net_arch: [64, 64], activation_fn: relu}
  eval_freq: 100000
  checkpoint_freq: 500000
  n_eval_episodes: 20
PamArm-v0-pressure:
  <<: *td3_pressure
