algo: ppo
env: PamArmRandom-v0
control: pressure
seed: 0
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
  git: cc4818d
command: python -m baselines.train --algo ppo --control pressure --seed 0 --out models/residual-fuzzy-pid-pressure/seed0
  --residual fuzzy-pid --timesteps 2000000 --no-progress --no-tensorboard
status: finished
runs:
- from_timesteps: 0
  to_timesteps: 2002944
  wall_s: 164.1
  fps: 12207.5
  interrupted: false
num_timesteps: 2002944
train_wall_s: 164.1
final_eval:
  results: -22.676706149854347
  ep_lengths: 200.0
  rms_deg: 0.017133889446555882
  max_deg: 0.06750363698811994
  ee_rms_mm: 0.1634070363593336
  air_nl: 0.6616046672827939
  net_air_nl: 0.6558743491425176
  switches: 0.0
  paper_return: -3.0616662759413646
  paper_rms_deg: 0.0033385468401528917
  paper_max_deg: 0.01319068069969708
  paper_ee_rms_mm: 0.03356917310798757
  paper_air_nl: 0.19411373833344028
  paper_net_air_nl: 0.1879669062769133
  paper_switches: 0.0
