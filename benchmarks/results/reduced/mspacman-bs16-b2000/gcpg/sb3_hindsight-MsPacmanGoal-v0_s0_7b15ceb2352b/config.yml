config:
  algo: gcpg
  env_id: sb3_hindsight/MsPacmanGoal-v0
  seed: 0
  n_batches: 2000
  eval_freq: 125
  n_eval_episodes: 60
  policy: CnnPolicy
  hyperparams:
    policy_kwargs: dict(net_arch=[], weight_init='glorot')
    batch_size: 16
    learning_rate: 5.0e-05
    baseline: false
  env_kwargs: {}
  n_envs: 1
  device: cpu
  label: null
  config_key: sb3_hindsight/MsPacmanGoal-v0-bs16
seed: 0
versions:
  sb3_hindsight: 0.1.0
  stable_baselines3: 2.9.2
  torch: 2.13.0+cpu
  gymnasium: 1.4.0
  numpy: 2.4.6
git:
  revision: 99e8de1a3976f8f54490495e2d1e95c9d1bb9fe2
  dirty: false
label: GCPG
setting_hash: 09bb6cd38267
run_hash: 7b15ceb2352b
