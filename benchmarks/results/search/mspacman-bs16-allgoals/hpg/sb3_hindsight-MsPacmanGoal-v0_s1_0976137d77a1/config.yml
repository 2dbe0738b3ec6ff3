config:
  algo: hpg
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
    max_active_goals: null
  env_kwargs: {}
  n_envs: 1
  device: cpu
  label: HPG-allgoals
  config_key: sb3_hindsight/MsPacmanGoal-v0-bs16
seed: 1
versions:
  sb3_hindsight: 0.1.0
  stable_baselines3: 2.9.2
  torch: 2.13.0+cpu
  gymnasium: 1.4.0
  numpy: 2.4.6
git:
  revision: 8a219b0672aefa6f491a8545839f9afa0317a4ab
  dirty: false
label: HPG-allgoals
setting_hash: b926b145a7b3
run_hash: 0976137d77a1
