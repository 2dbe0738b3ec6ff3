config:
  algo: hpg
  env_id: sb3_hindsight/FetchPushDiscrete-v0
  seed: 1
  n_batches: 1000
  eval_freq: 50
  n_eval_episodes: 64
  policy: MultiInputPolicy
  hyperparams:
    policy_kwargs: dict(net_arch=[256, 256, 256], activation_fn=nn.Tanh, weight_init='glorot')
    batch_size: 2
    learning_rate: 5.0e-05
    baseline: false
    max_active_goals: 8
  env_kwargs: {}
  n_envs: 1
  device: cpu
  label: null
  config_key: sb3_hindsight/FetchPushDiscrete-v0
seed: 1
versions:
  sb3_hindsight: 0.1.0
  stable_baselines3: 2.9.2
  torch: 2.13.0+cpu
  gymnasium: 1.4.0
  numpy: 2.4.6
git:
  revision: 560a15da3d7d20c9caea91b93262117a28570c63
  dirty: true
label: HPG
setting_hash: 4a7d59859471
run_hash: 4215eaab2149
