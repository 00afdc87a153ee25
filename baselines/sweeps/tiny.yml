# The sweep tests/test_sweep.py runs: 2 learning rates x 2 seeds of PPO in pressure mode, a few thousand
# env steps each (python -m baselines.sweep baselines/sweeps/tiny.yml; keys: docs/sweeps.md).
name: tiny
algo: ppo
control: pressure
seeds: [0, 1]
timesteps: 3072
n_envs: 4
hp:
  n_steps: 64
  batch_size: 128
  n_epochs: 2
  eval_freq: 512
  checkpoint_freq: 512
  n_eval_episodes: 2
space:
  learning_rate: [3.0e-4, 1.0e-3]
max_concurrent: 2
