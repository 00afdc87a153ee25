algo: ppo
env: PamArmRandom-v0
control: valves
seed: 2
residual: fuzzy-pid
residual_scale: 1.0
n_envs: 64
n_timesteps: 7000000
vec: native
hyperparams_file: baselines/hyperparams/residual/ppo.yml
hyperparams_key: PamArmRandom-v0
hyperparams:
  n_envs: 64
  n_timesteps: 7000000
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
    reward_weights:
      air: 0.2
env_kwargs:
  reward_weights:
    air: 0.2
  control: valves
eval:
  heldout:
    env: PamArmRandom-v0
    env_kwargs:
      reward_weights:
        air: 0.2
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
  git: 4663de6-dirty
command: python -m baselines.train --algo ppo --control valves --seed 2 --out models/residual-fuzzy-pid-valves-air/seed2
  --residual fuzzy-pid --timesteps 7000000 --hp env_kwargs.reward_weights.air=0.2
  --no-progress --no-tensorboard --resume
status: finished
runs:
- from_timesteps: 0
  to_timesteps: 3002368
  wall_s: 234.7
  fps: 12790.3
  interrupted: false
- from_timesteps: 3002368
  to_timesteps: 6000640
  wall_s: 187.7
  fps: 15977.1
  interrupted: false
- from_timesteps: 6000640
  to_timesteps: 7000064
  wall_s: 78.2
  fps: 12782.5
  interrupted: false
num_timesteps: 7000064
train_wall_s: 500.6
final_eval:
  results: -84.59682065886514
  ep_lengths: 200.0
  rms_deg: 0.10159328828881045
  max_deg: 0.34400903784086323
  ee_rms_mm: 1.0608555780735875
  air_nl: 0.8330982419073258
  net_air_nl: 0.7404825234459685
  switches: 192.95
  paper_return: -41.324393057083924
  paper_rms_deg: 0.13628815771741898
  paper_max_deg: 0.4397959510313716
  paper_ee_rms_mm: 1.1416281379072901
  paper_air_nl: 0.39321795462901593
  paper_net_air_nl: 0.3006035713797998
  paper_switches: 89.0
