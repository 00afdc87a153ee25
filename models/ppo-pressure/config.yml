algo: ppo
env: PamArmRandom-v0
control: pressure
seed: 0
n_envs: 64
n_timesteps: 7000000
vec: native
hyperparams_key: PamArmRandom-v0-pressure
hyperparams:
  n_envs: 64
  n_timesteps: 7000000
  policy: MlpPolicy
  normalize:
    norm_obs: true
    norm_reward: true
  n_steps: 64
  batch_size: 1024
  n_epochs: 5
  gamma: 0.98
  gae_lambda: 0.95
  learning_rate: lin_3.0e-4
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
  pam_gym: 0.1.0
  stable_baselines3: 2.9.2
  torch: 2.13.0+cpu
  gymnasium: 1.4.0
  numpy: 2.4.6
command: python -m baselines.train --algo ppo --control pressure --out runs/ppo-pressure
  --no-progress
status: finished
runs:
- from_timesteps: 0
  to_timesteps: 7000064
  wall_s: 1395.1
  fps: 5017.6
  interrupted: false
num_timesteps: 7000064
train_wall_s: 1395.1
final_eval:
  results: -48.3676346200795
  ep_lengths: 200.0
  rms_deg: 0.3433883424826634
  max_deg: 0.9352991271893897
  ee_rms_mm: 4.849006034102038
  air_nl: 1.514983362351884
  switches: 0.0
  paper_return: -26.074179861097377
  paper_rms_deg: 0.376071116845052
  paper_max_deg: 1.0330661651217339
  paper_ee_rms_mm: 4.6753239785949035
  paper_air_nl: 0.9066474942552242
  paper_switches: 0.0
