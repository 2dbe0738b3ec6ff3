config:
  algo: gcpg
  env_id: sb3_hindsight/FourRooms-v0
  seed: 1
  n_batches: 1700
  eval_freq: 17
  n_eval_episodes: 256
  policy: MultiInputPolicy
  hyperparams:
    policy_kwargs: dict(net_arch=[256, 256], activation_fn=nn.Tanh, weight_init='truncated_normal')
    learning_rate: 0.005
    baseline: false
    baseline_learning_rate: 0.0001
    batch_size: 16
  env_kwargs: {}
  n_envs: 1
  device: cpu
  label: null
  config_key: sb3_hindsight/FourRooms-v0-bs16
seed: 1
versions:
  sb3_hindsight: 0.1.0
  stable_baselines3: 2.9.2
  torch: 2.13.0+cpu
  gymnasium: 1.4.0
  numpy: 2.4.6
git:
  revision: a33e349ca493b75885879de7616716950f94bb79
  dirty: true
label: GCPG
setting_hash: cffc5a693958
run_hash: cc0988945100
