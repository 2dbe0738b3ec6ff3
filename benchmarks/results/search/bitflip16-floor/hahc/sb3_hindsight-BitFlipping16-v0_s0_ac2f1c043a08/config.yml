config:
  algo: hahc
  env_id: sb3_hindsight/BitFlipping16-v0
  seed: 0
  n_batches: 15000
  eval_freq: 150
  n_eval_episodes: 256
  policy: MultiInputPolicy
  hyperparams:
    policy_kwargs: dict(net_arch=[256, 256], activation_fn=nn.Tanh, weight_init='truncated_normal',
      probability_floor=1e-12, time_scale=1/16)
    learning_rate: 0.0001
    critic: mc
    critic_learning_rate: 1.0e-06
    max_active_goals: 8
    batch_size: 2
  env_kwargs: {}
  n_envs: 1
  device: cpu
  label: HAHC_MC-floor-timescale
  config_key: sb3_hindsight/BitFlipping16-v0
seed: 0
versions:
  sb3_hindsight: 0.1.0
  stable_baselines3: 2.9.2
  torch: 2.13.0+cpu
  gymnasium: 1.4.0
  numpy: 2.4.6
git:
  revision: a819b2c9b139d66d83482c0bb554912fea6c7acf
  dirty: false
label: HAHC_MC-floor-timescale
setting_hash: fd035ea7b683
run_hash: ac2f1c043a08
