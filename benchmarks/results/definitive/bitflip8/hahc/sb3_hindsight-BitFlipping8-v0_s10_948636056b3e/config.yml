config:
  algo: hahc
  env_id: sb3_hindsight/BitFlipping8-v0
  seed: 10
  n_batches: 2000
  eval_freq: 20
  n_eval_episodes: 256
  policy: MultiInputPolicy
  hyperparams:
    policy_kwargs: dict(net_arch=[256, 256], activation_fn=nn.Tanh, weight_init='truncated_normal')
    learning_rate: 0.001
    critic: expected_sarsa
    critic_learning_rate: 1.0e-06
    max_active_goals: 8
    batch_size: 2
  env_kwargs: {}
  n_envs: 1
  device: cpu
  label: null
  config_key: sb3_hindsight/BitFlipping8-v0
seed: 10
versions:
  sb3_hindsight: 0.1.0
  stable_baselines3: 2.9.2
  torch: 2.13.0+cpu
  gymnasium: 1.4.0
  numpy: 2.4.6
git:
  revision: 0ddb737629674e2b8d42b274bc66bed1c61aec42
  dirty: false
machine:
  cpu: AMD EPYC
  torch_cpu_capability: AVX2
  platform: Linux-6.18.44-fc-v5701-x86_64-with-glibc2.36
label: HAHC_B
setting_hash: fc9cda265cd1
run_hash: 948636056b3e
