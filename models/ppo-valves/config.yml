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
  pam_gym: 0.1.0
  stable_baselines3: 2.9.2
  torch: 2.13.0+cpu
  gymnasium: 1.4.0
  numpy: 2.4.6
  git: bc8b8d4-dirty
command: python -m baselines.train --algo ppo --control valves --out runs/ppo-valves-v2
  --no-progress
status: finished
runs:
- from_timesteps: 0
  to_timesteps: 10002432
  wall_s: 940.0
  fps: 10641.3
  interrupted: false
num_timesteps: 10002432
train_wall_s: 940.0
final_eval:
  results: -14.532496233001686
  ep_lengths: 200.0
  rms_deg: 0.1377306531933582
  max_deg: 0.3741774884186484
  ee_rms_mm: 1.7919185500445187
  air_nl: 1.6644828547166477
  switches: 221.65
  paper_return: -7.324968330135098
  paper_rms_deg: 0.1038533693533999
  paper_max_deg: 0.21566473926291876
  paper_ee_rms_mm: 1.211044908249599
  paper_air_nl: 1.1121978678255768
  paper_switches: 97.0
