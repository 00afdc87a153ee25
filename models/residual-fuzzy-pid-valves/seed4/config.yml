algo: ppo
env: PamArmRandom-v0
control: valves
seed: 4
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
  git: 4cbf571
command: python -m baselines.train --algo ppo --control valves --seed 4 --out models/residual-fuzzy-pid-valves/seed4
  --residual fuzzy-pid --timesteps 3000000 --no-progress --no-tensorboard
status: finished
runs:
- from_timesteps: 0
  to_timesteps: 3002368
  wall_s: 178.8
  fps: 16795.7
  interrupted: false
num_timesteps: 3002368
train_wall_s: 178.8
final_eval:
  results: -116.63452416725131
  ep_lengths: 200.0
  rms_deg: 1.025109599207792
  max_deg: 3.905215273711766
  ee_rms_mm: 12.005704155132607
  air_nl: 1.965193571452772
  net_air_nl: 1.2283018510944455
  switches: 196.4
  paper_return: -53.78515170622277
  paper_rms_deg: 0.8537324921201234
  paper_max_deg: 3.209632396049182
  paper_ee_rms_mm: 8.087343501010645
  paper_air_nl: 0.6881429700145097
  paper_net_air_nl: 0.4101332852574767
  paper_switches: 66.0
