algo: ppo
env: PamArmRandom-v0
control: pressure
seed: 1
residual: fuzzy-pid
residual_scale: 1.0
n_envs: 64
n_timesteps: 2000000
vec: native
hyperparams_file: baselines/hyperparams/residual/ppo.yml
hyperparams_key: PamArmRandomPressure-v0
hyperparams:
  n_envs: 64
  n_timesteps: 2000000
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
  policy_kwargs: dict(net_arch=dict(pi=[64, 64], vf=[64, 64]), activation_fn=nn.Tanh,
    log_std_init=-2.5)
  vec_env_wrapper:
  - baselines.residual_vec_env.ResidualVecEnv:
      base: fuzzy-pid
  callback: null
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
  pam_gym: 0.4.0
  stable_baselines3: 2.9.2
  torch: 2.13.0+cpu
  gymnasium: 1.4.0
  numpy: 2.4.6
  git: b9e7519
command: python -m baselines.train --algo ppo --control pressure --seed 1 --out models/residual-fuzzy-pid-pressure/seed1
  --residual fuzzy-pid --timesteps 2000000 --no-progress --no-tensorboard
status: finished
runs:
- from_timesteps: 0
  to_timesteps: 2002944
  wall_s: 109.1
  fps: 18358.6
  interrupted: false
num_timesteps: 2002944
train_wall_s: 109.1
final_eval:
  results: -25.309112361018887
  ep_lengths: 200.0
  rms_deg: 0.05071567676328377
  max_deg: 0.1400182777106302
  ee_rms_mm: 0.44411363812397064
  air_nl: 0.5854014192702557
  net_air_nl: 0.5794675376270874
  switches: 0.0
  paper_return: -4.551859420191018
  paper_rms_deg: 0.004251072991238875
  paper_max_deg: 0.011735303643919183
  paper_ee_rms_mm: 0.04625649421257592
  paper_air_nl: 0.19592306122647374
  paper_net_air_nl: 0.18976577027376051
  paper_switches: 0.0
