config:
  algo: hahc
  env_id: sb3_hindsight/BitFlipping8-v0
  seed: 12
  n_batches: 5000
  eval_freq: 50
  n_eval_episodes: 256
  policy: MultiInputPolicy
  hyperparams:
    policy_kwargs: dict(net_arch=[256, 256], activation_fn=nn.Tanh, weight_init='truncated_normal')
    learning_rate: 0.001
    critic: mc
    critic_learning_rate: 1.0e-07
    max_active_goals: 8
    batch_size: 2
  env_kwargs: {}
  n_envs: 1
  device: cpu
  label: HAHC_MC-b5000
  config_key: sb3_hindsight/BitFlipping8-v0
seed: 12
versions:
  sb3_hindsight: 0.1.0
  stable_baselines3: 2.9.2
  torch: 2.13.0+cpu
  gymnasium: 1.4.0
  numpy: 2.4.6
git:
  revision: 9497ce825f898785f874e276ba5ac9fea57384b8
  dirty: true
machine:
  cpu: AMD EPYC
  torch_cpu_capability: AVX2
  platform: Linux-6.18.44-fc-v5701-x86_64-with-glibc2.36
label: HAHC_MC-b5000
setting_hash: 9ccac37b2b0b
run_hash: bf8c8c8c5328
