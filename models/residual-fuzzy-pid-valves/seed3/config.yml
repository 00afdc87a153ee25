algo: ppo
env: PamArmRandom-v0
control: valves
seed: 3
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
command: python -m baselines.train --algo ppo --control valves --seed 3 --out models/residual-fuzzy-pid-valves/seed3
  --residual fuzzy-pid --timesteps 3000000 --no-progress --no-tensorboard
status: finished
runs:
- from_timesteps: 0
  to_timesteps: 3002368
  wall_s: 173.4
  fps: 17312.3
  interrupted: false
num_timesteps: 3002368
train_wall_s: 173.4
final_eval:
  results: -117.94264530504101
  ep_lengths: 200.0
  rms_deg: 1.0278402300138376
  max_deg: 3.7469117157310103
  ee_rms_mm: 11.093302337129572
  air_nl: 1.9394172297975298
  net_air_nl: 1.361148207125893
  switches: 205.85
  paper_return: -56.36948291816608
  paper_rms_deg: 0.9923770491771476
  paper_max_deg: 3.226794328354903
  paper_ee_rms_mm: 9.18741134065589
  paper_air_nl: 0.7547417412821532
  paper_net_air_nl: 0.6349410499641869
  paper_switches: 96.0
