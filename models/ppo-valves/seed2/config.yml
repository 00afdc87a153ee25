algo: ppo
env: PamArmRandom-v0
control: valves
seed: 2
residual: null
residual_scale: null
n_envs: 64
n_timesteps: 6000000
vec: native
hyperparams_file: baselines/hyperparams/ppo.yml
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
  env_kwargs:
    reward_weights:
      tracking_far: 1.0
env_kwargs:
  reward_weights:
    tracking_far: 1.0
  control: valves
eval:
  heldout:
    env: PamArmRandom-v0
    env_kwargs:
      reward_weights:
        tracking_far: 1.0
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
  git: 5537c78-dirty
command: python -m baselines.train --algo ppo --control valves --seed 2 --out models/ppo-valves/seed2
  --timesteps 6000000 --no-progress --no-tensorboard --resume
status: finished
runs:
- from_timesteps: 0
  to_timesteps: 3002368
  wall_s: 161.9
  fps: 18545.9
  interrupted: false
- from_timesteps: 3002368
  to_timesteps: 6000640
  wall_s: 238.3
  fps: 12581.0
  interrupted: false
num_timesteps: 6000640
train_wall_s: 400.2
final_eval:
  results: -127.46834369616886
  ep_lengths: 200.0
  rms_deg: 7.744032739877494
  max_deg: 18.47833047032686
  ee_rms_mm: 124.24634373171334
  air_nl: 1.7247894921712035
  net_air_nl: 0.7756191178341145
  switches: 195.45
  paper_return: -48.19505016717951
  paper_rms_deg: 1.2947994175418436
  paper_max_deg: 2.9022424575239456
  paper_ee_rms_mm: 16.542687149411567
  paper_air_nl: 1.1891085583517294
  paper_net_air_nl: 0.40129163713641414
  paper_switches: 84.0
