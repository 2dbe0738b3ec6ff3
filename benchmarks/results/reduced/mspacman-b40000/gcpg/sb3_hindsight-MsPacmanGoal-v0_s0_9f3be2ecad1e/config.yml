config:
  algo: gcpg
  env_id: sb3_hindsight/MsPacmanGoal-v0
  seed: 0
  n_batches: 40000
  eval_freq: 400
  n_eval_episodes: 240
  policy: CnnPolicy
  hyperparams:
    policy_kwargs: dict(net_arch=[], weight_init='glorot')
    batch_size: 2
    learning_rate: 5.0e-05
    baseline: false
  env_kwargs: {}
  n_envs: 1
  device: cpu
  label: null
  config_key: sb3_hindsight/MsPacmanGoal-v0
seed: 0
versions:
  sb3_hindsight: 0.1.0
  stable_baselines3: 2.9.2
  torch: 2.13.0+cpu
  gymnasium: 1.4.0
  numpy: 2.4.6
git:
  revision: 0ed7bdd00b437cfc1c5992c78f8cde6474cab21a
  dirty: false
label: GCPG
setting_hash: 6bb1d6ee0545
run_hash: 9f3be2ecad1e
