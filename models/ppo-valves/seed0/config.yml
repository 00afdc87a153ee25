algo: ppo
env: PamArmRandom-v0
control: valves
seed: 0
residual: null
residual_scale: null
n_envs: 64
n_timesteps: 3000000
vec: native
hyperparams_key: PamArmRandom-v0-valves
hyperparams:
  n_envs: 64
  n_timesteps: 3000000
  policy: MlpPolicy
  normalize:
    norm_obs: true
    norm_reward: true
  n_steps: 64
  batch_size: 1024
  n_epochs: 5
  gamma: 0.98
  gae_lambda: 0.95
  learning_rate: 0.0003
  clip_range: 0.2
  ent_coef: 0.0
  max_grad_norm: 0.5
  policy_kwargs:
    net_arch:
      pi:
      - 64
      - 64
      vf:
      - 64
      - 64
    activation_fn: tanh
  eval_freq: 250000
  checkpoint_freq: 1000000
  n_eval_episodes: 20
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
  pam_gym: 0.4.0
  stable_baselines3: 2.9.2
  torch: 2.13.0+cpu
  gymnasium: 1.4.0
  numpy: 2.4.6
  git: 0b04ecd-dirty
command: python -m baselines.train --algo ppo --control valves --seed 0 --out models/ppo-valves/seed0
  --timesteps 3000000 --no-progress --no-tensorboard
status: finished
runs:
- from_timesteps: 0
  to_timesteps: 3002368
  wall_s: 796.4
  fps: 3769.9
  interrupted: false
num_timesteps: 3002368
train_wall_s: 796.4
final_eval:
  results: -173.5209981773431
  ep_lengths: 200.0
  rms_deg: 13.700925723550734
  max_deg: 43.13624528516848
  ee_rms_mm: 163.430949304151
  air_nl: 1.8537406271203074
  net_air_nl: 1.0512693464547809
  switches: 12.3
  paper_return: -81.22422004705645
  paper_rms_deg: 12.749510182117048
  paper_max_deg: 29.246042993970153
  paper_ee_rms_mm: 151.45870330265186
  paper_air_nl: 1.713066164352332
  paper_net_air_nl: 0.945336270558808
  paper_switches: 12.0
