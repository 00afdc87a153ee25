# PPO for PamArm (rl-baselines3-zoo style: "<env id>-<control>" -> hyperparameters).
# Keys: constructor arguments of stable_baselines3.PPO, or baselines.train.TRAIN_KEYS.
# Floats need a dot (3.0e-4): yaml.safe_load reads "3e-4" as a string. "lin_<x>": linear decay to 0.
# Budgets: at most 30 min on the 2-core machine, measured with other jobs sharing the cores:
# valves 10M steps in 15.5-26 min (10.7k-6.4k fps), pressure 7M in 23 min (5.0k fps; the pressure-mode
# simulation costs more per step). Learned valve policies: see docs/rl_baselines.md.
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
# Residual policies (baselines.train --residual BASE; agents/residual.py): the same PPO on the
# correction of a classical controller. Pressure: the Gaussian starts narrow (std exp(-2.5) = 0.08 of a
# pressure step), so exploration stays near the base's precision; valves: train.py starts the flip
# logits at agents.residual.FLIP_LOGIT.
PamArmRandom-v0-pressure-residual: &ppo_pressure_residual
  <<: *ppo_pressure
  policy_kwargs: {net_arch: {pi: [64, 64], vf: [64, 64]}, activation_fn: tanh, log_std_init: -2.5}
PamArmRandom-v0-valves-residual: &ppo_valves_residual
  <<: *ppo_valves
PamArm-v0-pressure-residual:
  <<: *ppo_pressure_residual
PamArm-v0-valves-residual:
  <<: *ppo_valves_residual
