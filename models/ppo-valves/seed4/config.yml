algo: ppo
env: PamArmRandom-v0
control: valves
seed: 4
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
  git: 8f898e9
command: python -m baselines.train --algo ppo --control valves --seed 4 --out models/ppo-valves/seed4
  --timesteps 3000000 --no-progress --no-tensorboard --resume
status: finished
runs:
- from_timesteps: 0
  to_timesteps: 675840
  wall_s: 59.5
  fps: 11350.5
  interrupted: true
- from_timesteps: 675840
  to_timesteps: 3002368
  wall_s: 624.5
  fps: 3725.6
  interrupted: false
num_timesteps: 3002368
train_wall_s: 684.0
final_eval:
  results: -164.16337387926356
  ep_lengths: 200.0
  rms_deg: 10.690685873945382
  max_deg: 29.588588537532008
  ee_rms_mm: 134.8116412356848
  air_nl: 1.3222634487894072
  net_air_nl: 0.430589092926175
  switches: 18.3
  paper_return: -79.17894341078471
  paper_rms_deg: 11.216176284204469
  paper_max_deg: 23.125980571796717
  paper_ee_rms_mm: 105.15763810918826
  paper_air_nl: 0.4493145164348035
  paper_net_air_nl: 0.28945846835595995
  paper_switches: 7.0
