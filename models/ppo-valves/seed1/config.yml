algo: ppo
env: PamArmRandom-v0
control: valves
seed: 1
residual: null
residual_scale: null
n_envs: 64
n_timesteps: 3000000
vec: native
hyperparams_file: baselines/hyperparams/ppo.yml
hyperparams_key: PamArmRandom-v0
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
  learning_rate: 0.0003
  clip_range: 0.2
  ent_coef: 0.0
  max_grad_norm: 0.5
  policy_kwargs: dict(net_arch=dict(pi=[64, 64], vf=[64, 64]), activation_fn=nn.Tanh)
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
  git: 389c384
command: python -m baselines.train --algo ppo --control valves --seed 1 --out models/ppo-valves/seed1
  --timesteps 3000000 --no-progress --no-tensorboard --resume
status: finished
runs:
- from_timesteps: 0
  to_timesteps: 1448896
  wall_s: 100.0
  fps: 14488.9
  interrupted: true
- from_timesteps: 1448896
  to_timesteps: 3001280
  wall_s: 116.1
  fps: 13368.7
  interrupted: false
num_timesteps: 3001280
train_wall_s: 216.1
final_eval:
  results: -166.1566215405209
  ep_lengths: 200.0
  rms_deg: 12.209136189018224
  max_deg: 26.05399603250247
  ee_rms_mm: 156.34407487466825
  air_nl: 1.2319033806701793
  net_air_nl: 0.1862935000711064
  switches: 10.25
  paper_return: -77.65075242312167
  paper_rms_deg: 12.379100499798287
  paper_max_deg: 26.67351025607336
  paper_ee_rms_mm: 122.4427374901534
  paper_air_nl: 1.0579148131421103
  paper_net_air_nl: 0.11965124097240643
  paper_switches: 9.0
