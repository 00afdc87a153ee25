# Written by baselines/tune_fuzzy.py; the agent 'fuzzy-pressure-tuned' loads 'params'.
agent: fuzzy-pressure-tuned
base_agent: fuzzy-pressure
control: pressure
params:
  e_range: [0.04015, 0.006139]
  edot_range: [0.03471, 0.05873]
  dp_max: [21310.0, 3974.0]
objective: 0.03868614497701302
training_metrics:
  objective: 0.03868614497701302
  paper_line:
    objective: 0.029818399268308843
    rms_deg: [0.002234121447650051, 0.030749126442860562]
    air_nl: 0.2665355064610707
    contact_fraction: 0.0
  random_smooth:
    objective: 0.04755389068571719
    rms_deg: [0.008818713736346922, 0.025006655809292042]
    air_nl: 0.6128241182579541
    contact_fraction: 0.0
defaults:
  params: {e_range: 0.05, edot_range: 0.1, dp_max: 10000.0}
  objective: 0.08800135489235218
  training_metrics:
    objective: 0.08800135489235218
    paper_line:
      objective: 0.03940159625993059
      rms_deg: [0.006154543317394023, 0.04953211237945212]
      air_nl: 0.23116536823015033
      contact_fraction: 0.0
    random_smooth:
      objective: 0.13660111352477378
      rms_deg: [0.13576731277257023, 0.02837748226716254]
      air_nl: 1.0905743200981473
      contact_fraction: 0.0
training_data:
  paper_line: {episodes: 1}
  random_smooth:
    split: train
    episodes: 8
    env_seeds: [0, 7]
objective_definition: 0.5 J(paper_line) + 0.5 mean J(random_smooth train); J = (RMS e1 + RMS e2)/2 [deg] + 0.05
  * air [NL] + 10.0 * contact fraction
optimizer:
  method: scipy.optimize.differential_evolution
  seed: 0
  maxiter: 40
  popsize: 8
  evaluations: 2626
  nit: 40
  message: Maximum number of iterations has been exceeded.
  space: log10
  bounds:
    e_range[0]: [0.001, 0.3]
    e_range[1]: [0.001, 0.3]
    edot_range[0]: [0.01, 10.0]
    edot_range[1]: [0.01, 10.0]
    dp_max[0]: [1000.0, 100000.0]
    dp_max[1]: [1000.0, 100000.0]
wall_time_s: 140.3
created: '2026-12-13T03:14:00Z'
command: python -m baselines.tune_fuzzy --control pressure
