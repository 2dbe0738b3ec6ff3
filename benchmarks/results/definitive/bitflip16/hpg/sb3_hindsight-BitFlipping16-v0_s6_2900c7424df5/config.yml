config:
  algo: hpg
  env_id: sb3_hindsight/BitFlipping16-v0
  seed: 6
  n_batches: 1000
  eval_freq: 10
  n_eval_episodes: 256
  policy: MultiInputPolicy
  hyperparams:
    policy_kwargs: dict(net_arch=[256, 256], activation_fn=nn.Tanh, weight_init='truncated_normal',
      probability_floor=1e-12)
    learning_rate: 0.001
    baseline: true
    baseline_learning_rate: 1.0e-06
    max_active_goals: 8
    batch_size: 16
  env_kwargs: {}
  n_envs: 1
  device: cpu
  label: HPG+B-floor-baseline1e-6
  config_key: sb3_hindsight/BitFlipping16-v0-bs16
seed: 6
versions:
  sb3_hindsight: 0.1.0
  stable_baselines3: 2.9.2
  torch: 2.13.0+cpu
  gymnasium: 1.4.0
  numpy: 2.4.6
git:
  revision: 4b8db98c71bf4d9b5426ddcd8ffbdd22c051f650
  dirty: false
label: HPG+B-floor-baseline1e-6
setting_hash: b1702e517307
run_hash: 2900c7424df5
