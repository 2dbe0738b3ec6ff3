config:
  algo: hahc
  env_id: sb3_hindsight/EmptyRoom-v0
  seed: 1
  n_batches: 2200
  eval_freq: 22
  n_eval_episodes: 256
  policy: MultiInputPolicy
  hyperparams:
    policy_kwargs: dict(net_arch=[256, 256], activation_fn=nn.Tanh, weight_init='truncated_normal')
    learning_rate: 0.0005
    critic: mc
    critic_learning_rate: 0.0001
    max_active_goals: 8
    batch_size: 2
    weighted_critic_targets: false
  env_kwargs: {}
  n_envs: 1
  device: cpu
  label: HAHC_MC-ordinary
  config_key: sb3_hindsight/EmptyRoom-v0
seed: 1
versions:
  sb3_hindsight: 0.1.0
  stable_baselines3: 2.9.2
  torch: 2.13.0+cpu
  gymnasium: 1.4.0
  numpy: 2.4.6
git:
  revision: b48f60ea9949cd7938d2cc2f563cc85137117a26
  dirty: false
label: HAHC_MC-ordinary
setting_hash: 9e3b9c4adf1a
run_hash: ee141c1fa210
