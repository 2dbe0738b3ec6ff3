config:
  algo: hpg
  env_id: sb3_hindsight/BitFlipping16-v0
  seed: 4
  n_batches: 15000
  eval_freq: 150
  n_eval_episodes: 256
  policy: MultiInputPolicy
  hyperparams:
    policy_kwargs: dict(net_arch=[256, 256], activation_fn=nn.Tanh, weight_init='truncated_normal')
    learning_rate: 0.001
    baseline: false
    baseline_learning_rate: 1.0e-05
    max_active_goals: null
    batch_size: 2
  env_kwargs: {}
  n_envs: 1
  device: cpu
  label: HPG-allgoals
  config_key: sb3_hindsight/BitFlipping16-v0
seed: 4
versions:
  sb3_hindsight: 0.1.0
  stable_baselines3: 2.9.2
  torch: 2.13.0+cpu
  gymnasium: 1.4.0
  numpy: 2.4.6
git:
  revision: 6d8426fcbedf2b8ed4430ea53c357be4fcb4556b
  dirty: false
label: HPG-allgoals
setting_hash: ebd9de86c46c
run_hash: e0b491a850de
