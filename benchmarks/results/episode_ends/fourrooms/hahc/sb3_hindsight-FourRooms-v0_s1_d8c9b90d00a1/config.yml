config:
  algo: hahc
  env_id: sb3_hindsight/FourRooms-v0
  seed: 1
  n_batches: 10000
  eval_freq: 100
  n_eval_episodes: 256
  policy: MultiInputPolicy
  hyperparams:
    policy_kwargs: dict(net_arch=[256, 256], activation_fn=nn.Tanh, weight_init='truncated_normal',
      init_std=0.01, critic_init_std=None, time_scale=1.0, probability_floor=0.0)
    learning_rate: 0.0005
    critic: mc
    critic_learning_rate: 1.0e-07
    max_active_goals: 8
    critic_steps: 1
    correct_first_action: false
    weighted_critic_targets: true
    bootstrap_cut_short: true
    include_pursued_goals: true
    reward_offset: auto
    batch_size: 2
  env_kwargs: {}
  n_envs: 1
  device: cpu
  label: HAHC_MC-bootstrap-pursued
  config_key: sb3_hindsight/FourRooms-v0
seed: 1
versions:
  sb3_hindsight: 0.1.0
  stable_baselines3: 2.9.2
  torch: 2.13.0+cpu
  gymnasium: 1.4.0
  numpy: 2.4.6
git:
  revision: 688e5209fedc161b2105061263e88a972cf51634
  dirty: false
machine:
  cpu: AMD EPYC
  torch_cpu_capability: AVX2
  platform: Linux-6.18.44-fc-v5701-x86_64-with-glibc2.36
label: HAHC_MC-bootstrap-pursued
setting_hash: 9a71671433a5
run_hash: d8c9b90d00a1
