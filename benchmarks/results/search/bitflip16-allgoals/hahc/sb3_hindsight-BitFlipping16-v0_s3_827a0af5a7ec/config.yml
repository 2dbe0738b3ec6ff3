config:
  algo: hahc
  env_id: sb3_hindsight/BitFlipping16-v0
  seed: 3
  n_batches: 15000
  eval_freq: 150
  n_eval_episodes: 256
  policy: MultiInputPolicy
  hyperparams:
    policy_kwargs: dict(net_arch=[256, 256], activation_fn=nn.Tanh, weight_init='truncated_normal',
      probability_floor=1e-12)
    learning_rate: 0.0001
    critic: expected_sarsa
    critic_learning_rate: 1.0e-07
    max_active_goals: null
    batch_size: 2
  env_kwargs: {}
  n_envs: 1
  device: cpu
  label: HAHC_B-floor-allgoals
  config_key: sb3_hindsight/BitFlipping16-v0
seed: 3
versions:
  sb3_hindsight: 0.1.0
  stable_baselines3: 2.9.2
  torch: 2.13.0+cpu
  gymnasium: 1.4.0
  numpy: 2.4.6
git:
  revision: 4090c6fa911231d6fe3d8913b1e965c3d1533498
  dirty: true
label: HAHC_B-floor-allgoals
setting_hash: 65979756f4dd
run_hash: 827a0af5a7ec
