algo: ppo
env: PamArmRandom-v0
control: valves
seed: 4
residual: fuzzy-pid
residual_scale: 1.0
n_envs: 64
n_timesteps: 6000000
vec: native
hyperparams_file: baselines/hyperparams/residual/ppo.yml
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
  pam_gym: 0.4.1
  stable_baselines3: 2.9.2
  torch: 2.13.0+cpu
  gymnasium: 1.4.0
  numpy: 2.4.6
  git: 9212807-dirty
command: python -m baselines.train --algo ppo --control valves --seed 4 --out models/residual-fuzzy-pid-valves/seed4
  --residual fuzzy-pid --timesteps 6000000 --no-progress --no-tensorboard --resume
status: finished
runs:
- from_timesteps: 0
  to_timesteps: 3002368
  wall_s: 178.8
  fps: 16795.7
  interrupted: false
- from_timesteps: 3002368
  to_timesteps: 6000640
  wall_s: 179.6
  fps: 16693.9
  interrupted: false
num_timesteps: 6000640
train_wall_s: 358.4
final_eval:
  results: -57.86271456615155
  ep_lengths: 200.0
  rms_deg: 0.05756560911653016
  max_deg: 0.22807345943609209
  ee_rms_mm: 0.6226217571300185
  air_nl: 1.926997564496943
  net_air_nl: 1.2097309474904887
  switches: 418.85
  paper_return: -27.308134875022777
  paper_rms_deg: 0.045476886308550915
  paper_max_deg: 0.16849809311981376
  paper_ee_rms_mm: 0.4818294209543861
  paper_air_nl: 1.0163486664442103
  paper_net_air_nl: 0.3181074840681377
  paper_switches: 184.0
