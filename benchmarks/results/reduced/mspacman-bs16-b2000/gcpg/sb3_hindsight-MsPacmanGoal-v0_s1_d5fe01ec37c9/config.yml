config:
  algo: gcpg
  env_id: sb3_hindsight/MsPacmanGoal-v0
  seed: 1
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
seed: 1
versions:
  sb3_hindsight: 0.1.0
  stable_baselines3: 2.9.2
  torch: 2.13.0+cpu
  gymnasium: 1.4.0
  numpy: 2.4.6
git:
  revision: 2aeee44590a77f793be1b123e578a620de40bf7f
  dirty: false
label: GCPG
setting_hash: 09bb6cd38267
run_hash: d5fe01ec37c9
