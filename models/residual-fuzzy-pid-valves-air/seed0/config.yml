algo: ppo
env: PamArmRandom-v0
control: valves
seed: 0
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
command: python -m baselines.train --algo ppo --control valves --seed 0 --out models/residual-fuzzy-pid-valves-air/seed0
  --residual fuzzy-pid --timesteps 7000000 --hp env_kwargs.reward_weights.air=0.2
  --no-progress --no-tensorboard --resume
status: finished
runs:
- from_timesteps: 0
  to_timesteps: 3002368
  wall_s: 430.7
  fps: 6971.2
  interrupted: false
- from_timesteps: 3002368
  to_timesteps: 6000640
  wall_s: 228.9
  fps: 13097.1
  interrupted: false
- from_timesteps: 6000640
  to_timesteps: 7000064
  wall_s: 76.2
  fps: 13116.8
  interrupted: false
num_timesteps: 7000064
train_wall_s: 735.8
final_eval:
  results: -86.53073542780845
  ep_lengths: 200.0
  rms_deg: 0.11993907665806672
  max_deg: 0.49906585127622394
  ee_rms_mm: 1.219726483992555
  air_nl: 0.8299763372271117
  net_air_nl: 0.6970024977351514
  switches: 198.9
  paper_return: -42.644601472446425
  paper_rms_deg: 0.2922847987804877
  paper_max_deg: 1.1065868203233267
  paper_ee_rms_mm: 2.4644683456320364
  paper_air_nl: 0.33122044149426216
  paper_net_air_nl: 0.3387531813048897
  paper_switches: 102.0
