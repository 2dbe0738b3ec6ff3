config:
  algo: gcpg
  env_id: sb3_hindsight/BitFlipping8-v0
  seed: 7
  n_batches: 5000
  eval_freq: 50
  n_eval_episodes: 256
  policy: MultiInputPolicy
  hyperparams:
    policy_kwargs: dict(net_arch=[256, 256], activation_fn=nn.Tanh, weight_init='truncated_normal')
    learning_rate: 0.0005
    baseline: false
    baseline_learning_rate: 0.0001
    batch_size: 2
  env_kwargs: {}
  n_envs: 1
  device: cpu
  label: GCPG-b5000
  config_key: sb3_hindsight/BitFlipping8-v0
seed: 7
versions:
  sb3_hindsight: 0.1.0
  stable_baselines3: 2.9.2
  torch: 2.13.0+cpu
  gymnasium: 1.4.0
  numpy: 2.4.6
git:
  revision: 015865ff1f5451362d37961fdcf0facec4def89d
  dirty: true
label: GCPG-b5000
setting_hash: f9684cd02a67
run_hash: c33690a8a26b
