# PPO for PamArm (rl-baselines3-zoo style: "<env id>-<control>" -> hyperparameters).
# Keys: constructor arguments of stable_baselines3.PPO, or baselines.train.TRAIN_KEYS.
# Floats need a dot or an exponent with a dot (3.0e-4): yaml.safe_load reads "3e-4" as a string.
PamArmRandom-v0-valves: &ppo_valves
  n_envs: 64
  n_timesteps: 10000000
  policy: MlpPolicy
  normalize: {norm_obs: true, norm_reward: true}
  n_steps: 64
  batch_size: 1024
  n_epochs: 5
  gamma: 0.98
  gae_lambda: 0.95
  learning_rate: 3.0e-4
  clip_range: 0.2
  ent_coef: 0.0
  max_grad_norm: 0.5
  policy_kwargs: {net_arch: {pi: [64, 64], vf: [64, 64]}, activation_fn: tanh}
  eval_freq: 250000
  checkpoint_freq: 1000000
  n_eval_episodes: 20
PamArmRandom-v0-pressure:
  <<: *ppo_valves
PamArm-v0-valves:
  <<: *ppo_valves
PamArm-v0-pressure:
  <<: *ppo_valves
