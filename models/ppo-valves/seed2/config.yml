algo: ppo
env: PamArmRandom-v0
control: valves
seed: 2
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
command: python -m baselines.train --algo ppo --control valves --seed 2 --out models/ppo-valves/seed2
  --timesteps 3000000 --no-progress --no-tensorboard
status: finished
runs:
- from_timesteps: 0
  to_timesteps: 3002368
  wall_s: 226.1
  fps: 13279.4
  interrupted: false
num_timesteps: 3002368
train_wall_s: 226.1
final_eval:
  results: -162.74469842853486
  ep_lengths: 200.0
  rms_deg: 9.843023434318363
  max_deg: 20.558826630691954
  ee_rms_mm: 128.84414456202745
  air_nl: 1.1543740440663073
  net_air_nl: 0.16159016176126187
  switches: 19.85
  paper_return: -70.4174513043062
  paper_rms_deg: 3.0785376900375385
  paper_max_deg: 7.060547443754927
  paper_ee_rms_mm: 34.93096661779532
  paper_air_nl: 0.9079992345590266
  paper_net_air_nl: 0.24824482016353078
  paper_switches: 15.0
