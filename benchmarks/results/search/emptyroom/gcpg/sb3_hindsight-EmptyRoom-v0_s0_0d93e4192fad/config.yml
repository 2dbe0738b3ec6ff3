config:
  algo: gcpg
  env_id: sb3_hindsight/EmptyRoom-v0
  seed: 0
  n_batches: 2200
  eval_freq: 22
  n_eval_episodes: 256
  policy: MultiInputPolicy
  hyperparams:
    policy_kwargs: dict(net_arch=[256, 256], activation_fn=nn.Tanh, weight_init='truncated_normal')
    learning_rate: 0.0005
    baseline: true
    baseline_learning_rate: 0
    batch_size: 2
  env_kwargs: {}
  n_envs: 1
  device: cpu
  label: GCPG+B-frozen
  config_key: sb3_hindsight/EmptyRoom-v0
seed: 0
versions:
  sb3_hindsight: 0.1.0
  stable_baselines3: 2.9.2
  torch: 2.13.0+cpu
  gymnasium: 1.4.0
  numpy: 2.4.6
git:
  revision: 909e8147d8a4ac0ec4402e9c5b720f2ab71caf60
  dirty: true
label: GCPG+B-frozen
setting_hash: 5ea4bfc0f3d2
run_hash: 0d93e4192fad
