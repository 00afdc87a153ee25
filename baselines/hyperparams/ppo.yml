# PPO for PamArm (rl-baselines3-zoo style: "<env id>-<control>" -> hyperparameters).
# Keys: constructor arguments of stable_baselines3.PPO, or baselines.train.TRAIN_KEYS.
# Floats need a dot (3.0e-4): yaml.safe_load reads "3e-4" as a string. "lin_<x>": linear decay to 0.
# Budgets: at most 30 min on the 2-core machine (measured: valves 10M steps in 26 min at 6.4k fps
# while other jobs shared the cores; the pressure-mode simulation is slower per step).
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
PamArmRandom-v0-pressure: &ppo_pressure
  <<: *ppo_valves
  n_timesteps: 7000000
  learning_rate: lin_3.0e-4
PamArm-v0-valves:
  <<: *ppo_valves
PamArm-v0-pressure:
  <<: *ppo_pressure
