algo: ppo
env: PamArmRandom-v0
control: valves
seed: 4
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
command: python -m baselines.train --algo ppo --control valves --seed 4 --out models/ppo-valves/seed4
  --timesteps 6000000 --no-progress --no-tensorboard --resume
status: finished
runs:
- from_timesteps: 0
  to_timesteps: 3002368
  wall_s: 174.6
  fps: 17191.3
  interrupted: false
- from_timesteps: 3002368
  to_timesteps: 6000640
  wall_s: 206.0
  fps: 14554.7
  interrupted: false
num_timesteps: 6000640
train_wall_s: 380.6
final_eval:
  results: -126.76148871216097
  ep_lengths: 200.0
  rms_deg: 7.74275157676377
  max_deg: 18.4727620777549
  ee_rms_mm: 124.26373154027098
  air_nl: 1.706482625251073
  net_air_nl: 0.7578597261787617
  switches: 194.85
  paper_return: -49.59257488421939
  paper_rms_deg: 1.2993686187434392
  paper_max_deg: 2.9122954667739602
  paper_ee_rms_mm: 16.646858174208557
  paper_air_nl: 1.1789182500525919
  paper_net_air_nl: 0.38663905674093324
  paper_switches: 77.0
