config:
  algo: gcpg
  env_id: sb3_hindsight/FourRooms-v0
  seed: 11
  n_batches: 1700
  eval_freq: 17
  n_eval_episodes: 256
  policy: MultiInputPolicy
  hyperparams:
    policy_kwargs: dict(net_arch=[256, 256], activation_fn=nn.Tanh, weight_init='truncated_normal')
    learning_rate: 0.0005
    baseline: true
    baseline_learning_rate: 0.0001
    batch_size: 16
  env_kwargs: {}
  n_envs: 1
  device: cpu
  label: null
  config_key: sb3_hindsight/FourRooms-v0-bs16
seed: 11
versions:
  sb3_hindsight: 0.1.0
  stable_baselines3: 2.9.2
  torch: 2.13.0+cpu
  gymnasium: 1.4.0
  numpy: 2.4.6
git:
  revision: c36654bc0dffc97c137f7f9b88d5c094a6451058
  dirty: false
machine:
  cpu: AMD EPYC
  torch_cpu_capability: AVX2
  platform: Linux-6.18.44-fc-v5701-x86_64-with-glibc2.36
label: GCPG+B
setting_hash: 01c052a73750
run_hash: 77516df2a0f1
