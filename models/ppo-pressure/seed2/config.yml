algo: ppo
env: PamArmRandom-v0
control: pressure
seed: 2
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
command: python -m baselines.train --algo ppo --control pressure --seed 2 --out models/ppo-pressure/seed2
  --no-progress --no-tensorboard
status: finished
runs:
- from_timesteps: 0
  to_timesteps: 3002368
  wall_s: 152.7
  fps: 19667.2
  interrupted: false
num_timesteps: 3002368
train_wall_s: 152.7
final_eval:
  results: -40.29739938266643
  ep_lengths: 200.0
  rms_deg: 0.03328966593672949
  max_deg: 0.11336224716415728
  ee_rms_mm: 0.45212879460027694
  air_nl: 0.5875762027693094
  net_air_nl: 0.5815989730334877
  switches: 0.0
  paper_return: -12.066287949993969
  paper_rms_deg: 0.00901857083840108
  paper_max_deg: 0.027892671855298846
  paper_ee_rms_mm: 0.10090608939908136
  paper_air_nl: 0.15857400706861577
  paper_net_air_nl: 0.15239969142677076
  paper_switches: 0.0
