config:
  algo: hac
  env_id: sb3_hindsight/BitFlipping8-v0
  seed: 0
  n_batches: 2000
  eval_freq: 20
  n_eval_episodes: 256
  policy: MultiInputPolicy
  hyperparams:
    policy_kwargs: dict(net_arch=[256, 256], activation_fn=nn.Tanh, weight_init='truncated_normal')
    learning_rate: 0.0001
    critic: mc
    critic_learning_rate: 0.0001
    max_active_goals: 8
    batch_size: 2
  env_kwargs: {}
  n_envs: 1
  device: cpu
  label: null
  config_key: sb3_hindsight/BitFlipping8-v0
seed: 0
versions:
  sb3_hindsight: 0.1.0
  stable_baselines3: 2.9.2
  torch: 2.13.0+cpu
  gymnasium: 1.4.0
  numpy: 2.4.6
git:
  revision: 772db005cbe1c2496bc811f0edbe3123d63f6e83
  dirty: true
label: HAC_MC
setting_hash: 9cabed5cead0
run_hash: 512556a74a8a
