config:
  algo: hpg
  env_id: sb3_hindsight/BitFlipping16-v0
  seed: 4
  n_batches: 15000
  eval_freq: 150
  n_eval_episodes: 256
  policy: MultiInputPolicy
  hyperparams:
    policy_kwargs: dict(net_arch=[256, 256], activation_fn=nn.Tanh, weight_init='truncated_normal',
      init_std=0.01, critic_init_std=None, time_scale=1.0, relative_goal=True, probability_floor=0.0)
    learning_rate: 0.001
    baseline: false
    baseline_learning_rate: 1.0e-05
    max_active_goals: 8
    weighted: true
    per_decision: true
    importance_weights: true
    reward_offset: auto
    batch_size: 2
  env_kwargs: {}
  n_envs: 1
  device: cpu
  label: HPG relative goal
  config_key: sb3_hindsight/BitFlipping16-v0
seed: 4
versions:
  sb3_hindsight: 0.1.0
  stable_baselines3: 2.9.2
  torch: 2.13.0+cpu
  gymnasium: 1.4.0
  numpy: 2.4.6
git:
  revision: c4403cc1c6bb989d013620636c0a9322c33daac6
  dirty: true
machine:
  cpu: AMD EPYC
  torch_cpu_capability: AVX2
  platform: Linux-6.18.44-fc-v5701-x86_64-with-glibc2.36
label: HPG relative goal
setting_hash: 0a788984946f
run_hash: 021e68bdcc50
