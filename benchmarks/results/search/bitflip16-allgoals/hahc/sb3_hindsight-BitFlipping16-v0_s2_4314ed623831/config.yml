config:
  algo: hahc
  env_id: sb3_hindsight/BitFlipping16-v0
  seed: 2
  n_batches: 15000
  eval_freq: 150
  n_eval_episodes: 256
  policy: MultiInputPolicy
  hyperparams:
    policy_kwargs: dict(net_arch=[256, 256], activation_fn=nn.Tanh, weight_init='truncated_normal',
      probability_floor=1e-12)
    learning_rate: 5.0e-05
    critic: mc
    critic_learning_rate: 1.0e-07
    max_active_goals: null
    batch_size: 2
  env_kwargs: {}
  n_envs: 1
  device: cpu
  label: HAHC_MC-floor-allgoals
  config_key: sb3_hindsight/BitFlipping16-v0
seed: 2
versions:
  sb3_hindsight: 0.1.0
  stable_baselines3: 2.9.2
  torch: 2.13.0+cpu
  gymnasium: 1.4.0
  numpy: 2.4.6
git:
  revision: 999ccc68a526da76ec47eb9f0514bfe3079a8ea8
  dirty: false
label: HAHC_MC-floor-allgoals
setting_hash: 95733f1677eb
run_hash: 4314ed623831
