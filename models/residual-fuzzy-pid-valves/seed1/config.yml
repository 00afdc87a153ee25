algo: ppo
env: PamArmRandom-v0
control: valves
seed: 1
residual: fuzzy-pid
residual_scale: 1.0
n_envs: 64
n_timesteps: 6000000
vec: native
hyperparams_file: baselines/hyperparams/residual/ppo.yml
hyperparams_key: PamArmRandom-v0
hyperparams:
  n_envs: 64
  n_timesteps: 6000000
  policy: MlpPolicy
  normalize: dict(norm_obs=True, norm_reward=True)
  n_steps: 64
  batch_size: 1024
  n_epochs: 5
  gamma: 0.98
  gae_lambda: 0.95
  learning_rate: 0.0003
  clip_range: 0.2
  ent_coef: 0.0
  max_grad_norm: 0.5
  policy_kwargs: dict(net_arch=dict(pi=[64, 64], vf=[64, 64]), activation_fn=nn.Tanh)
  vec_env_wrapper:
  - baselines.residual_vec_env.ResidualVecEnv:
      base: fuzzy-pid
  callback: baselines.residual_vec_env.FlipLogitCallback
env_kwargs:
  control: valves
eval:
  heldout:
    env: PamArmRandom-v0
    env_kwargs:
      control: valves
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
  pam_gym: 0.4.1
  stable_baselines3: 2.9.2
  torch: 2.13.0+cpu
  gymnasium: 1.4.0
  numpy: 2.4.6
  git: '9212807'
command: python -m baselines.train --algo ppo --control valves --seed 1 --out models/residual-fuzzy-pid-valves/seed1
  --residual fuzzy-pid --timesteps 6000000 --no-progress --no-tensorboard --resume
status: finished
runs:
- from_timesteps: 0
  to_timesteps: 3002368
  wall_s: 230.8
  fps: 13008.1
  interrupted: false
- from_timesteps: 3002368
  to_timesteps: 6000640
  wall_s: 179.2
  fps: 16728.4
  interrupted: false
num_timesteps: 6000640
train_wall_s: 410.0
final_eval:
  results: -60.814630502330445
  ep_lengths: 200.0
  rms_deg: 0.0674093768219239
  max_deg: 0.2510463132384843
  ee_rms_mm: 0.7695809582941938
  air_nl: 1.959596389060085
  net_air_nl: 1.235677956185517
  switches: 413.6
  paper_return: -26.322737399157468
  paper_rms_deg: 0.04288664590421829
  paper_max_deg: 0.11448333610624514
  paper_ee_rms_mm: 0.4511162534940707
  paper_air_nl: 1.0515149262298116
  paper_net_air_nl: 0.34169816430858657
  paper_switches: 191.0
