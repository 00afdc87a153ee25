# Written by baselines/tune_fuzzy.py; the agent 'fuzzy-pressure-tuned' loads 'params'.
agent: fuzzy-pressure-tuned
base_agent: fuzzy-pressure
control: pressure
params:
  e_range: [0.101, 0.05292]
  edot_range: [0.1704, 0.453]
  dp_max: [98740.0, 20760.0]
objective: 0.04068718009921124
training_metrics:
  objective: 0.04068718009921124
  paper_line:
    objective: 0.03126769952011837
    rms_deg: [0.0020437819123172653, 0.03804024399682059]
    air_nl: 0.22451373131098873
    contact_fraction: 0.0
  random_smooth:
    objective: 0.050106660678304105
    rms_deg: [0.006146785796617785, 0.031022114897200782]
    air_nl: 0.6304442066278966
    contact_fraction: 0.0
defaults:
  params: {e_range: 0.02, edot_range: 0.12, dp_max: 10000.0}
  objective: 1.6262448645895076
  training_metrics:
    objective: 1.6262448645895076
    paper_line:
      objective: 0.03336285265219359
      rms_deg: [0.009541816878662745, 0.03180569823760143]
      air_nl: 0.2537819018812299
      contact_fraction: 0.0
    random_smooth:
      objective: 3.2191268765268215
      rms_deg: [5.437598799048083, 0.7541973323799984]
      air_nl: 1.589576216255615
      contact_fraction: 0.004375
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
wall_time_s: 87.8
created: '2026-12-13T02:47:31Z'
command: python -m baselines.tune_fuzzy --control pressure
