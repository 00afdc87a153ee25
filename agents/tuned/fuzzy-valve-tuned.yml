# Written by baselines/tune_fuzzy.py; the agent 'fuzzy-valve-tuned' loads 'params'.
agent: fuzzy-valve-tuned
base_agent: fuzzy-valve
control: valves
params:
  e_range: [0.0001867, 0.0001711]
  edot_range: [0.9469, 1.124]
objective: 2.659567743426718
training_metrics:
  objective: 2.659567743426718
  paper_line:
    objective: 0.9146334744016411
    rms_deg: [0.8475420302229146, 0.9086159473466864]
    air_nl: 0.7310897123368127
    contact_fraction: 0.0
  random_smooth:
    objective: 4.404502012451795
    rms_deg: [6.057589419099726, 2.6305492083727224]
    air_nl: 1.2086539743114426
    contact_fraction: 0.0
defaults:
  params: {e_range: 0.0003, edot_range: 1.0}
  objective: 3.049345571017241
  training_metrics:
    objective: 3.049345571017241
    paper_line:
      objective: 1.138529085615837
      rms_deg: [1.1942045158739294, 0.9918485012125444]
      air_nl: 0.9100515414520011
      contact_fraction: 0.0
    random_smooth:
      objective: 4.960162056418644
      rms_deg: [6.732191548113924, 3.059314388405019]
      air_nl: 1.2881817631834531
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
  evaluations: 1314
  nit: 40
  message: Maximum number of iterations has been exceeded.
  space: log10
  bounds:
    e_range[0]: [0.0001, 0.1]
    e_range[1]: [0.0001, 0.1]
    edot_range[0]: [0.01, 10.0]
    edot_range[1]: [0.01, 10.0]
wall_time_s: 94.8
created: '2026-12-13T03:14:54Z'
command: python -m baselines.tune_fuzzy --control valves
