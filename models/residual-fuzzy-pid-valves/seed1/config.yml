algo: ppo
env: PamArmRandom-v0
control: valves
seed: 1
residual: fuzzy-pid
residual_scale: 1.0
n_envs: 64
n_timesteps: 3000000
vec: native
hyperparams_file: baselines/hyperparams/residual/ppo.yml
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
  vec_env_wrapper:
  - baselines.residual_vec_env.ResidualVecEnv:
      base: fuzzy-pid
  callback: baselines.residual_vec_env.FlipLogitCallback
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
  git: f013af9-dirty
command: python -m baselines.train --algo ppo --control valves --seed 1 --out models/residual-fuzzy-pid-valves/seed1
  --residual fuzzy-pid --timesteps 3000000 --no-progress --no-tensorboard
status: finished
runs:
- from_timesteps: 0
  to_timesteps: 3002368
  wall_s: 230.8
  fps: 13008.1
  interrupted: false
num_timesteps: 3002368
train_wall_s: 230.8
final_eval:
  results: -122.63354855189422
  ep_lengths: 200.0
  rms_deg: 1.357907779170406
  max_deg: 4.808946721969461
  ee_rms_mm: 15.720755757230194
  air_nl: 2.369505459988785
  net_air_nl: 1.6850856990728313
  switches: 221.45
  paper_return: -55.74705590670876
  paper_rms_deg: 1.1057540273434114
  paper_max_deg: 4.029130011519573
  paper_ee_rms_mm: 9.877791520889327
  paper_air_nl: 0.7218686695089045
  paper_net_air_nl: 0.37369906681980924
  paper_switches: 57.0
