config:
  algo: gcpg
  env_id: sb3_hindsight/EmptyRoom-v0
  seed: 0
  n_batches: 200
  eval_freq: 2
  n_eval_episodes: 256
  policy: MultiInputPolicy
  hyperparams:
    policy_kwargs: dict(net_arch=[256, 256], activation_fn=nn.Tanh, weight_init='truncated_normal')
    learning_rate: 0.005
    baseline: false
    baseline_learning_rate: 0.0001
    batch_size: 16
  env_kwargs: {}
  n_envs: 1
  device: cpu
  label: null
  config_key: sb3_hindsight/EmptyRoom-v0-bs16
seed: 0
versions:
  sb3_hindsight: 0.1.0
  stable_baselines3: 2.9.2
  torch: 2.13.0+cpu
  gymnasium: 1.4.0
  numpy: 2.4.6
git:
  revision: 6d6ca0f7223ee3d8a49d11ca565dcdcca6257460
  dirty: true
label: GCPG
setting_hash: 4924c6a90fbd
run_hash: 385e313c413a
