config:
  algo: hpg
  env_id: sb3_hindsight/FetchPushDiscrete-v0
  seed: 0
  n_batches: 1500
  eval_freq: 125
  n_eval_episodes: 64
  policy: MultiInputPolicy
  hyperparams:
    policy_kwargs: dict(net_arch=[256, 256, 256], activation_fn=nn.Tanh, weight_init='glorot')
    batch_size: 16
    learning_rate: 0.0001
    baseline: false
    max_active_goals: 3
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
  revision: afa6e6e59d31b0bc70998396142f44cca9b10091
  dirty: false
label: HPG
setting_hash: 1a727844e653
run_hash: dbb6cdcb4ae1
