config:
  algo: gcpg
  env_id: sb3_hindsight/FetchPushDiscrete-v0
  seed: 0
  n_batches: 600
  eval_freq: 30
  n_eval_episodes: 64
  policy: MultiInputPolicy
  hyperparams:
    policy_kwargs: dict(net_arch=[256, 256, 256], activation_fn=nn.Tanh, weight_init='glorot')
    batch_size: 16
    learning_rate: 5.0e-05
    baseline: false
  env_kwargs: {}
  n_envs: 1
  device: cpu
  label: null
  config_key: sb3_hindsight/FetchPushDiscrete-v0-bs16
seed: 0
versions:
  sb3_hindsight: 0.1.0
  stable_baselines3: 2.9.2
  torch: 2.13.0+cpu
  gymnasium: 1.4.0
  numpy: 2.4.6
git:
  revision: 560a15da3d7d20c9caea91b93262117a28570c63
  dirty: true
label: GCPG
setting_hash: 53ee8afa06bf
run_hash: aee8a9f0d73b
