config:
  algo: hac
  env_id: sb3_hindsight/BitFlipping8-v0
  seed: 9
  n_batches: 5000
  eval_freq: 50
  n_eval_episodes: 256
  policy: MultiInputPolicy
  hyperparams:
    policy_kwargs: dict(net_arch=[256, 256], activation_fn=nn.Tanh, weight_init='truncated_normal')
    learning_rate: 0.001
    critic: mc
    critic_learning_rate: 1.0e-06
    max_active_goals: 8
    batch_size: 2
  env_kwargs: {}
  n_envs: 1
  device: cpu
  label: HAC_MC-critic1e-6-b5000
  config_key: sb3_hindsight/BitFlipping8-v0
seed: 9
versions:
  sb3_hindsight: 0.1.0
  stable_baselines3: 2.9.2
  torch: 2.13.0+cpu
  gymnasium: 1.4.0
  numpy: 2.4.6
git:
  revision: c12260472a9c655c20ccba8824eb2d80bb7999c9
  dirty: false
label: HAC_MC-critic1e-6-b5000
setting_hash: 9e5764ea807f
run_hash: 9f7b362d0aa9
