config:
  algo: hppo
  env_id: sb3_hindsight/BitFlipping16-v0
  seed: 8
  n_batches: 1500
  eval_freq: 15
  n_eval_episodes: 256
  policy: MultiInputPolicy
  hyperparams:
    policy_kwargs: dict(net_arch=[256, 256], activation_fn=nn.ReLU, weight_init='default',
      init_std=0.01, critic_init_std=None, time_scale=1.0, relative_goal=True, raw_goal=False,
      probability_floor=0.0, log_std_init=0.0, state_dependent_std=False, squash_output=False,
      normalize_observations=False)
    learning_rate: 0.0003
    n_epochs: 4
    n_minibatches: 4
    clip_range: 0.2
    target_kl: null
    ent_coef: 0.0
    normalize_advantage: true
    max_grad_norm: 0.5
    baseline: true
    critic_learning_rate: 0.001
    gamma: 0.9
    gae_lambda: 0.95
    max_active_goals: null
    n_batch_goals: 16
    goal_selection: uniform
    pursued_goal_weight: 1.0
    importance_weights: true
    value_replay: 0
    exploration_epsilon: 0.0
    reward_offset: auto
    batch_size: 20
  env_kwargs: {}
  n_envs: 1
  device: cpu
  label: HPPO
  config_key: sb3_hindsight/BitFlipping16-v0
seed: 8
versions:
  sb3_hindsight: 0.1.0
  stable_baselines3: 2.9.2
  torch: 2.13.0+cpu
  gymnasium: 1.4.0
  numpy: 2.4.6
git:
  revision: 3c6108a088724fa88a72d6bb842d048f5cd95c9b
  dirty: true
machine:
  cpu: AMD EPYC
  torch_cpu_capability: AVX512
  platform: Linux-7.3.0-fc-v793-x86_64-with-glibc2.36
label: HPPO
setting_hash: 80688eaa76fb
run_hash: 6795456694c1
