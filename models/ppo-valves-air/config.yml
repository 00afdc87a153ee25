algo: ppo
env: PamArmRandom-v0
control: valves
seed: 0
n_envs: 64
n_timesteps: 10000000
vec: native
hyperparams_key: PamArmRandom-v0-valves
hyperparams:
  n_envs: 64
  n_timesteps: 10000000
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
    reward_weights:
      air: 1.0
env_kwargs:
  reward_weights:
    air: 1.0
  control: valves
eval:
  heldout:
    env: PamArmRandom-v0
    env_kwargs:
      reward_weights:
        air: 1.0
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
  pam_gym: 0.1.0
  stable_baselines3: 2.9.2
  torch: 2.13.0+cpu
  gymnasium: 1.4.0
  numpy: 2.4.6
  git: f8026cf-dirty
command: python -m baselines.train --algo ppo --control valves --out runs/ppo-valves-air
  --no-progress --hp env_kwargs.reward_weights.air=1.0
status: finished
runs:
- from_timesteps: 0
  to_timesteps: 10002432
  wall_s: 931.3
  fps: 10740.8
  interrupted: false
num_timesteps: 10002432
train_wall_s: 931.3
final_eval:
  results: -37.29433207865106
  ep_lengths: 200.0
  rms_deg: 0.26813701409997764
  max_deg: 0.6589964663807705
  ee_rms_mm: 3.7163886216630226
  air_nl: 0.1442518081678742
  switches: 135.0
  paper_return: -12.090434815785589
  paper_rms_deg: 0.2804619314244367
  paper_max_deg: 0.6104023115073671
  paper_ee_rms_mm: 2.2573558467851105
  paper_air_nl: 0.0
  paper_switches: 88.0
