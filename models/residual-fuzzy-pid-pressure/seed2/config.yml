algo: ppo
env: PamArmRandom-v0
control: pressure
seed: 2
residual: fuzzy-pid
residual_scale: 1.0
n_envs: 64
n_timesteps: 2000000
vec: native
hyperparams_file: baselines/hyperparams/residual/ppo.yml
hyperparams_key: PamArmRandomPressure-v0
hyperparams:
  n_envs: 64
  n_timesteps: 2000000
  policy: MlpPolicy
  normalize: dict(norm_obs=True, norm_reward=True)
  n_steps: 64
  batch_size: 1024
  n_epochs: 5
  gamma: 0.98
  gae_lambda: 0.95
  learning_rate: lin_3.0e-4
  clip_range: 0.2
  ent_coef: 0.0
  max_grad_norm: 0.5
  policy_kwargs: dict(net_arch=dict(pi=[64, 64], vf=[64, 64]), activation_fn=nn.Tanh,
    log_std_init=-2.5)
  vec_env_wrapper:
  - baselines.residual_vec_env.ResidualVecEnv:
      base: fuzzy-pid
  callback: null
env_kwargs:
  control: pressure
eval:
  heldout:
    env: PamArmRandom-v0
    env_kwargs:
      control: pressure
      task_kwargs:
        split: test
  paper_line: PamArm-v0
  n_eval_episodes: 20
  eval_freq: 250000
  seed: 10000
checkpoint_freq: 1000000
torch_threads: 1
versions:
  python: 3.11.7
  pam_gym: 0.4.0
  stable_baselines3: 2.9.2
  torch: 2.13.0+cpu
  gymnasium: 1.4.0
  numpy: 2.4.6
  git: b9e7519
command: python -m baselines.train --algo ppo --control pressure --seed 2 --out models/residual-fuzzy-pid-pressure/seed2
  --residual fuzzy-pid --timesteps 2000000 --no-progress --no-tensorboard
status: finished
runs:
- from_timesteps: 0
  to_timesteps: 2002944
  wall_s: 106.6
  fps: 18786.5
  interrupted: false
num_timesteps: 2002944
train_wall_s: 106.6
final_eval:
  results: -21.022979550763292
  ep_lengths: 200.0
  rms_deg: 0.010301463373916556
  max_deg: 0.037912232308133315
  ee_rms_mm: 0.11640999530535716
  air_nl: 0.5908382105902982
  net_air_nl: 0.585043129759051
  switches: 0.0
  paper_return: -5.585749813164031
  paper_rms_deg: 0.004788511227436913
  paper_max_deg: 0.01435383953352488
  paper_ee_rms_mm: 0.057834573496910395
  paper_air_nl: 0.20925075786001476
  paper_net_air_nl: 0.2031066031553231
  paper_switches: 0.0
