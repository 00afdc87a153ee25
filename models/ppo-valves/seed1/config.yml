algo: ppo
env: PamArmRandom-v0
control: valves
seed: 1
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
  git: 5537c78-dirty
command: python -m baselines.train --algo ppo --control valves --seed 1 --out models/ppo-valves/seed1
  --timesteps 6000000 --no-progress --no-tensorboard --resume
status: finished
runs:
- from_timesteps: 0
  to_timesteps: 3002368
  wall_s: 170.7
  fps: 17592.1
  interrupted: false
- from_timesteps: 3002368
  to_timesteps: 6000640
  wall_s: 194.5
  fps: 15416.4
  interrupted: false
num_timesteps: 6000640
train_wall_s: 365.2
final_eval:
  results: -170.2755581876422
  ep_lengths: 200.0
  rms_deg: 9.548617623250546
  max_deg: 22.94972067608966
  ee_rms_mm: 144.90807082018657
  air_nl: 1.024660284495328
  net_air_nl: 0.8855769119530625
  switches: 35.9
  paper_return: -83.54179768790284
  paper_rms_deg: 11.398321147758697
  paper_max_deg: 25.842566841126377
  paper_ee_rms_mm: 107.6961468238946
  paper_air_nl: 0.49173769638704246
  paper_net_air_nl: 0.5098865130000944
  paper_switches: 14.0
