algo: ppo
env: PamArmRandom-v0
control: valves
seed: 3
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
  git: 389c384
command: python -m baselines.train --algo ppo --control valves --seed 3 --out models/ppo-valves/seed3
  --timesteps 3000000 --no-progress --no-tensorboard
status: finished
runs:
- from_timesteps: 0
  to_timesteps: 3002368
  wall_s: 223.1
  fps: 13454.8
  interrupted: false
num_timesteps: 3002368
train_wall_s: 223.1
final_eval:
  results: -161.2569752854812
  ep_lengths: 200.0
  rms_deg: 10.709272644689278
  max_deg: 33.795669158079384
  ee_rms_mm: 141.89637024894827
  air_nl: 1.373494148140065
  net_air_nl: 0.38285910705100773
  switches: 17.4
  paper_return: -79.98229816793855
  paper_rms_deg: 12.347321695612345
  paper_max_deg: 27.199588137169805
  paper_ee_rms_mm: 113.38711317954382
  paper_air_nl: 1.15325269354395
  paper_net_air_nl: 0.22089343975170306
  paper_switches: 10.0
