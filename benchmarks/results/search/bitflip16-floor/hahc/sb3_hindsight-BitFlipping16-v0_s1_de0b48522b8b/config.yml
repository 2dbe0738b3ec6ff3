config:
  algo: hahc
  env_id: sb3_hindsight/BitFlipping16-v0
  seed: 1
  n_batches: 15000
  eval_freq: 150
  n_eval_episodes: 256
  policy: MultiInputPolicy
  hyperparams:
    policy_kwargs: dict(net_arch=[256, 256], activation_fn=nn.Tanh, weight_init='truncated_normal',
      probability_floor=1e-12)
    learning_rate: 0.0001
    critic: mc
    critic_learning_rate: 1.0e-06
    max_active_goals: 8
    batch_size: 2
    weighted_critic_targets: false
    correct_first_action: true
  env_kwargs: {}
  n_envs: 1
  device: cpu
  label: HAHC_MC-floor-ordinary-first
  config_key: sb3_hindsight/BitFlipping16-v0
seed: 1
versions:
  sb3_hindsight: 0.1.0
  stable_baselines3: 2.9.2
  torch: 2.13.0+cpu
  gymnasium: 1.4.0
  numpy: 2.4.6
git:
  revision: 9dfdf97a972e174641428f7aab13404571544943
  dirty: true
label: HAHC_MC-floor-ordinary-first
setting_hash: 9e07ca96d169
run_hash: de0b48522b8b
