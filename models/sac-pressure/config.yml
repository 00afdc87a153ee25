algo: sac
env: PamArmRandom-v0
control: pressure
seed: 0
n_envs: 32
n_timesteps: 2400000
vec: native
hyperparams_key: PamArmRandom-v0-pressure
hyperparams:
  n_envs: 32
  n_timesteps: 2400000
  policy: MlpPolicy
  normalize:
    norm_obs: true
    norm_reward: true
  learning_rate: lin_1.0e-3
  buffer_size: 500000
  learning_starts: 10000
  batch_size: 256
  tau: 0.01
  gamma: 0.98
  train_freq: 1
  gradient_steps: 1
  ent_coef: auto
  policy_kwargs:
    net_arch:
    - 64
    - 64
    activation_fn: relu
  eval_freq: 100000
  checkpoint_freq: 500000
  n_eval_episodes: 20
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
  eval_freq: 100000
  seed: 10000
checkpoint_freq: 500000
torch_threads: 1
versions:
  python: 3.11.7
  pam_gym: 0.1.0
  stable_baselines3: 2.9.2
  torch: 2.13.0+cpu
  gymnasium: 1.4.0
  numpy: 2.4.6
  git: 75a4683-dirty
command: python -m baselines.train --algo sac --control pressure --out runs/sac-pressure
  --no-progress
status: finished
runs:
- from_timesteps: 0
  to_timesteps: 2400000
  wall_s: 940.0
  fps: 2553.1
  interrupted: false
num_timesteps: 2400000
train_wall_s: 940.0
final_eval:
  results: -69.933480689678
  ep_lengths: 200.0
  rms_deg: 0.4012404957917788
  max_deg: 1.0646545179515194
  ee_rms_mm: 5.711065115777968
  air_nl: 2.1596920020966124
  switches: 0.0
  paper_return: -22.809331028360774
  paper_rms_deg: 0.3123866623438571
  paper_max_deg: 0.7315988950098441
  paper_ee_rms_mm: 3.131228331115799
  paper_air_nl: 1.5892441132972583
  paper_switches: 0.0
