config:
  algo: hpg
  env_id: sb3_hindsight/FourRooms-v0
  seed: 4
  n_batches: 1700
  eval_freq: 17
  n_eval_episodes: 256
  policy: MultiInputPolicy
  hyperparams:
    policy_kwargs: dict(net_arch=[256, 256], activation_fn=nn.Tanh, weight_init='truncated_normal')
    learning_rate: 0.001
    baseline: true
    baseline_learning_rate: 1.0e-05
    max_active_goals: 8
    batch_size: 16
  env_kwargs: {}
  n_envs: 1
  device: cpu
  label: null
  config_key: sb3_hindsight/FourRooms-v0-bs16
seed: 4
versions:
  sb3_hindsight: 0.1.0
  stable_baselines3: 2.9.2
  torch: 2.13.0+cpu
  gymnasium: 1.4.0
  numpy: 2.4.6
git:
  revision: f6b0f37e8198566482d4a69ff7714506f14fee89
  dirty: false
label: HPG+B
setting_hash: f6ba46d0316e
run_hash: 5ed585dc7fc4
