config:
  algo: gcpg
  env_id: sb3_hindsight/FetchPushDiscrete-v0
  seed: 1
  n_batches: 4000
  eval_freq: 125
  n_eval_episodes: 64
  policy: MultiInputPolicy
  hyperparams:
    policy_kwargs: dict(net_arch=[256, 256, 256], activation_fn=nn.Tanh, weight_init='glorot')
    batch_size: 16
    learning_rate: 0.0001
    baseline: false
  env_kwargs: {}
  n_envs: 1
  device: cpu
  label: null
  config_key: sb3_hindsight/FetchPushDiscrete-v0-bs16
seed: 1
versions:
  sb3_hindsight: 0.1.0
  stable_baselines3: 2.9.2
  torch: 2.13.0+cpu
  gymnasium: 1.4.0
  numpy: 2.4.6
git:
  revision: 852a2a177e13059caf128d0817787c4315c36fe4
  dirty: false
label: GCPG
setting_hash: bebadb2ab701
run_hash: 1e27fa2d7b5f
