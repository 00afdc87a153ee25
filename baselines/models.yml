# The learned configurations of results/compare (issue 14), trained by `python -m baselines.train_models`
# into models/<name>/seed<k>/: name -> baselines.train arguments (algo, control, residual, env,
# timesteps, hp overrides); hyperparameters otherwise from baselines/hyperparams/<algo>.yml.
# Budgets: valve-mode PPO at 3M steps (~7 min per seed alone on the 2-core machine; the 0.3.x-era
# ppo-valves reached 0.25 deg by 3.75M steps of its 10M); the residual pressure policy at 2M, plain PPO
# in pressure mode at the hyperparameter file's 7M.
ppo-valves:
  algo: ppo
  control: valves
  timesteps: 3000000
residual-fuzzy-pid-valves:
  algo: ppo
  control: valves
  residual: fuzzy-pid
  timesteps: 3000000
ppo-pressure:
  algo: ppo
  control: pressure
residual-fuzzy-pid-pressure:
  algo: ppo
  control: pressure
  residual: fuzzy-pid
  timesteps: 2000000
seeds: [0, 1, 2, 3, 4]
