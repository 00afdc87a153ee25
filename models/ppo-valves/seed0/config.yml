algo: ppo
env: PamArmRandom-v0
control: valves
seed: 0
residual: null
residual_scale: null
n_envs: 64
n_timesteps: 6000000
vec: native
hyperparams_file: baselines/hyperparams/ppo.yml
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
  env_kwargs:
    reward_weights:
      tracking_far: 1.0
env_kwargs:
  reward_weights:
    tracking_far: 1.0
  control: valves
eval:
  heldout:
    env: PamArmRandom-v0
    env_kwargs:
      reward_weights:
        tracking_far: 1.0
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
  git: 9212807-dirty
command: python -m baselines.train --algo ppo --control valves --seed 0 --out models/ppo-valves/seed0
  --timesteps 6000000 --no-progress --no-tensorboard --resume
status: finished
runs:
- from_timesteps: 0
  to_timesteps: 3002368
  wall_s: 184.6
  fps: 16264.7
  interrupted: false
- from_timesteps: 3002368
  to_timesteps: 6000640
  wall_s: 180.7
  fps: 16594.3
  interrupted: false
num_timesteps: 6000640
train_wall_s: 365.3
final_eval:
  results: -65.59946930472728
  ep_lengths: 200.0
  rms_deg: 0.09964978548594836
  max_deg: 0.3535242448896203
  ee_rms_mm: 1.308904577029387
  air_nl: 2.0556544190823565
  net_air_nl: 1.232311793552194
  switches: 380.65
  paper_return: -26.411313596018218
  paper_rms_deg: 0.06593184659312402
  paper_max_deg: 0.2077077138255549
  paper_ee_rms_mm: 0.5215155801407053
  paper_air_nl: 1.0193574191806596
  paper_net_air_nl: 0.3346348679430249
  paper_switches: 128.0
