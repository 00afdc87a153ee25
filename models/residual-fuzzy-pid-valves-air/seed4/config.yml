algo: ppo
env: PamArmRandom-v0
control: valves
seed: 4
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
command: python -m baselines.train --algo ppo --control valves --seed 4 --out models/residual-fuzzy-pid-valves-air/seed4
  --residual fuzzy-pid --timesteps 7000000 --hp env_kwargs.reward_weights.air=0.2
  --no-progress --no-tensorboard --resume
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
- from_timesteps: 6000640
  to_timesteps: 7000064
  wall_s: 81.5
  fps: 12268.8
  interrupted: false
num_timesteps: 7000064
train_wall_s: 439.9
final_eval:
  results: -89.6166873742348
  ep_lengths: 200.0
  rms_deg: 0.14010055217732878
  max_deg: 0.5217869207511955
  ee_rms_mm: 1.4316406793644048
  air_nl: 0.8517554733803256
  net_air_nl: 0.7129725411748854
  switches: 190.85
  paper_return: -40.53157973726321
  paper_rms_deg: 0.1623191376306721
  paper_max_deg: 0.6292581375422388
  paper_ee_rms_mm: 1.4297839530318166
  paper_air_nl: 0.36484700635820566
  paper_net_air_nl: 0.2152801293059301
  paper_switches: 79.0
