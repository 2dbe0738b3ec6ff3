config:
  algo: gcpg
  env_id: sb3_hindsight/BitFlipping8-v0
  seed: 12
  n_batches: 2000
  eval_freq: 20
  n_eval_episodes: 256
  policy: MultiInputPolicy
  hyperparams:
    policy_kwargs: dict(net_arch=[256, 256], activation_fn=nn.Tanh, weight_init='truncated_normal')
    learning_rate: 0.001
    baseline: true
    baseline_learning_rate: 0.001
    batch_size: 2
  env_kwargs: {}
  n_envs: 1
  device: cpu
  label: null
  config_key: sb3_hindsight/BitFlipping8-v0
seed: 12
versions:
  sb3_hindsight: 0.1.0
  stable_baselines3: 2.9.2
  torch: 2.13.0+cpu
  gymnasium: 1.4.0
  numpy: 2.4.6
git:
  revision: 4909ede84f4b57a729d17b6c289060df362cb6f7
  dirty: false
label: GCPG+B
setting_hash: 7127ff5b2aba
run_hash: 44a60203f86c
