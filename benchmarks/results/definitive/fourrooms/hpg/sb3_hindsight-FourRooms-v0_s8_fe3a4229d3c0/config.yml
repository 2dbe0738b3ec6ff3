config:
  algo: hpg
  env_id: sb3_hindsight/FourRooms-v0
  seed: 8
  n_batches: 10000
  eval_freq: 100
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
  config_key: sb3_hindsight/FourRooms-v0
seed: 8
versions:
  sb3_hindsight: 0.1.0
  stable_baselines3: 2.9.2
  torch: 2.13.0+cpu
  gymnasium: 1.4.0
  numpy: 2.4.6
git:
  revision: efca5223a2272283bf0dafe6266917936510421a
  dirty: true
label: HPG+B
setting_hash: 20d68119fec7
run_hash: fe3a4229d3c0
