config:
  algo: hpg
  env_id: sb3_hindsight/FetchPushDiscrete-v0
  seed: 0
  n_batches: 40000
  eval_freq: 400
  n_eval_episodes: 64
  policy: MultiInputPolicy
  hyperparams:
    policy_kwargs: dict(net_arch=[256, 256, 256], activation_fn=nn.Tanh, weight_init='glorot')
    batch_size: 2
    learning_rate: 0.0001
    baseline: false
    max_active_goals: 8
  env_kwargs: {}
  n_envs: 1
  device: cpu
  label: null
  config_key: sb3_hindsight/FetchPushDiscrete-v0
seed: 0
versions:
  sb3_hindsight: 0.1.0
  stable_baselines3: 2.9.2
  torch: 2.13.0+cpu
  gymnasium: 1.4.0
  numpy: 2.4.6
git:
  revision: 7648cae6584261576e9562663dafffc572fba79d
  dirty: false
label: HPG
setting_hash: f223b9ba2582
run_hash: 704118beac2d
