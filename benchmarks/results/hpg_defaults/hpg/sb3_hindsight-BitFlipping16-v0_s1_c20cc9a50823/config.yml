config:
  algo: hpg
  env_id: sb3_hindsight/BitFlipping16-v0
  seed: 1
  n_batches: 7500
  eval_freq: 75
  n_eval_episodes: 256
  policy: MultiInputPolicy
  hyperparams:
    policy_kwargs: dict(net_arch=[256, 256], activation_fn=nn.ReLU, weight_init='default',
      init_std=0.01, critic_init_std=None, time_scale=1.0, relative_goal=True, raw_goal=False,
      probability_floor=0.0)
    learning_rate: 0.0003
    baseline: false
    baseline_learning_rate: 1.0e-05
    max_active_goals: 8
    weighted: true
    per_decision: true
    importance_weights: true
    pursued_goal_weight: 1.0
    reward_offset: auto
    batch_size: 4
  env_kwargs: {}
  n_envs: 1
  device: cpu
  label: HPG recommended
  config_key: sb3_hindsight/BitFlipping16-v0
seed: 1
versions:
  sb3_hindsight: 0.1.0
  stable_baselines3: 2.9.2
  torch: 2.13.0+cpu
  gymnasium: 1.4.0
  numpy: 2.4.6
git:
  revision: fd8babcbe37cbec05bc47b6f5637f1b4b46ae0c3
  dirty: true
machine:
  cpu: AMD EPYC
  torch_cpu_capability: AVX512
  platform: Linux-7.3.0-fc-v793-x86_64-with-glibc2.36
label: HPG recommended
setting_hash: 8dfa1dfb1e50
run_hash: c20cc9a50823
