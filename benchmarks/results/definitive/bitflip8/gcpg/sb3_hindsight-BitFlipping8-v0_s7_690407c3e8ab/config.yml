config:
  algo: gcpg
  env_id: sb3_hindsight/BitFlipping8-v0
  seed: 7
  n_batches: 2000
  eval_freq: 20
  n_eval_episodes: 256
  policy: MultiInputPolicy
  hyperparams:
    policy_kwargs: dict(net_arch=[256, 256], activation_fn=nn.Tanh, weight_init='default')
    learning_rate: 0.001
    baseline: false
    baseline_learning_rate: 0.0005
    batch_size: 2
  env_kwargs: {}
  n_envs: 1
  device: cpu
  label: GCPG-torchinit
  config_key: sb3_hindsight/BitFlipping8-v0
seed: 7
versions:
  sb3_hindsight: 0.1.0
  stable_baselines3: 2.9.2
  torch: 2.13.0+cpu
  gymnasium: 1.4.0
  numpy: 2.4.6
git:
  revision: e03b9b41693e5e229f71c3feee72b6631ed66015
  dirty: true
label: GCPG-torchinit
setting_hash: 0c13a9b48079
run_hash: 690407c3e8ab
