config:
  algo: hac
  env_id: sb3_hindsight/BitFlipping16-v0
  seed: 5
  n_batches: 15000
  eval_freq: 150
  n_eval_episodes: 256
  policy: MultiInputPolicy
  hyperparams:
    policy_kwargs: dict(net_arch=[256, 256], activation_fn=nn.Tanh, weight_init='truncated_normal')
    learning_rate: 0.0005
    critic: td
    critic_learning_rate: 1.0e-05
    max_active_goals: 8
    batch_size: 2
  env_kwargs: {}
  n_envs: 1
  device: cpu
  label: null
  config_key: sb3_hindsight/BitFlipping16-v0
seed: 5
versions:
  sb3_hindsight: 0.1.0
  stable_baselines3: 2.9.2
  torch: 2.13.0+cpu
  gymnasium: 1.4.0
  numpy: 2.4.6
git:
  revision: ae31691a684ed36e0cc5c8c0d29069824cb54365
  dirty: true
label: HAC_B
setting_hash: 8a03d25f7e96
run_hash: 9872e5c98687
