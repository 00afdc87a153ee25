algo: ppo
env: PamArmRandom-v0
control: pressure
seed: 3
residual: null
residual_scale: null
n_envs: 64
n_timesteps: 3000000
vec: native
hyperparams_file: baselines/hyperparams/ppo.yml
hyperparams_key: PamArmRandomPressure-v0
hyperparams:
  n_envs: 64
  n_timesteps: 3000000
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
  policy_kwargs: dict(net_arch=dict(pi=[64, 64], vf=[64, 64]), activation_fn=nn.Tanh)
  env_kwargs:
    reward_weights:
      tracking_far: 1.0
env_kwargs:
  reward_weights:
    tracking_far: 1.0
  control: pressure
eval:
  heldout:
    env: PamArmRandom-v0
    env_kwargs:
      reward_weights:
        tracking_far: 1.0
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
  pam_gym: 0.4.1
  stable_baselines3: 2.9.2
  torch: 2.13.0+cpu
  gymnasium: 1.4.0
  numpy: 2.4.6
  git: 9212807-dirty
command: python -m baselines.train --algo ppo --control pressure --seed 3 --out models/ppo-pressure/seed3
  --no-progress --no-tensorboard
status: finished
runs:
- from_timesteps: 0
  to_timesteps: 3002368
  wall_s: 162.5
  fps: 18479.7
  interrupted: false
num_timesteps: 3002368
train_wall_s: 162.5
final_eval:
  results: -40.520607757599684
  ep_lengths: 200.0
  rms_deg: 0.0311527091339648
  max_deg: 0.09816913652587009
  ee_rms_mm: 0.4289888356485432
  air_nl: 0.5471498030166007
  net_air_nl: 0.5414075520003052
  switches: 0.0
  paper_return: -12.913171003594123
  paper_rms_deg: 0.016939580254969548
  paper_max_deg: 0.06007864473970416
  paper_ee_rms_mm: 0.16527701935231157
  paper_air_nl: 0.1776674043681471
  paper_net_air_nl: 0.17147351425013746
  paper_switches: 0.0
