config:
  algo: hpg
  env_id: sb3_hindsight/FourRooms-v0
  seed: 33
  n_batches: 10000
  eval_freq: 100
  n_eval_episodes: 256
  policy: MultiInputPolicy
  hyperparams:
    policy_kwargs: dict(net_arch=[256, 256], activation_fn=nn.Tanh, weight_init='truncated_normal',
      probability_floor=1e-12)
    learning_rate: 0.001
    baseline: true
    baseline_learning_rate: 0.0
    max_active_goals: 8
    batch_size: 2
  env_kwargs: {}
  n_envs: 1
  device: cpu
  label: HPG+B-floor-b+0
  config_key: sb3_hindsight/FourRooms-v0
seed: 33
versions:
  sb3_hindsight: 0.1.0
  stable_baselines3: 2.9.2
  torch: 2.13.0+cpu
  gymnasium: 1.4.0
  numpy: 2.4.6
git:
  revision: e2537943e2a23cce5504ee2c9ba878fce73e9f9b
  dirty: false
label: HPG+B-floor-b+0
setting_hash: ce983317c7f8
run_hash: 6e4561bdd412
