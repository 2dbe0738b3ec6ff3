config:
  algo: hpg
  env_id: sb3_hindsight/BitFlipping16-v0
  seed: 8
  n_batches: 15000
  eval_freq: 150
  n_eval_episodes: 256
  policy: MultiInputPolicy
  hyperparams:
    policy_kwargs: dict(net_arch=[256, 256], activation_fn=nn.Tanh, weight_init='truncated_normal')
    learning_rate: 0.001
    baseline: true
    baseline_learning_rate: 1.0e-05
    max_active_goals: 8
    batch_size: 2
  env_kwargs: {}
  n_envs: 1
  device: cpu
  label: null
  config_key: sb3_hindsight/BitFlipping16-v0
seed: 8
versions:
  sb3_hindsight: 0.1.0
  stable_baselines3: 2.9.2
  torch: 2.13.0+cpu
  gymnasium: 1.4.0
  numpy: 2.4.6
git:
  revision: ae31691a684ed36e0cc5c8c0d29069824cb54365
  dirty: true
label: HPG+B
setting_hash: 4dfb5025eeea
run_hash: 66e7d5085a25
