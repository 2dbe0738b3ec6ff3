config:
  algo: hpg
  env_id: sb3_hindsight/BitFlipping16-v0
  seed: 1
  n_batches: 1000
  eval_freq: 10
  n_eval_episodes: 256
  policy: MultiInputPolicy
  hyperparams:
    policy_kwargs: dict(net_arch=[256, 256], activation_fn=nn.Tanh, weight_init='truncated_normal')
    learning_rate: 0.001
    baseline: true
    baseline_learning_rate: 1.0e-06
    max_active_goals: 8
    batch_size: 16
  env_kwargs: {}
  n_envs: 1
  device: cpu
  label: null
  config_key: sb3_hindsight/BitFlipping16-v0-bs16
seed: 1
versions:
  sb3_hindsight: 0.1.0
  stable_baselines3: 2.9.2
  torch: 2.13.0+cpu
  gymnasium: 1.4.0
  numpy: 2.4.6
git:
  revision: 1d180e8bd37a048f4d27281eafab01fd0d30d3c3
  dirty: false
label: HPG+B
setting_hash: 8fbd3aab5671
run_hash: 2c27ef878cbb
