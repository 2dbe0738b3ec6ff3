config:
  algo: hpg
  env_id: sb3_hindsight/BitFlipping8-v0
  seed: 7
  n_batches: 2000
  eval_freq: 20
  n_eval_episodes: 256
  policy: MultiInputPolicy
  hyperparams:
    policy_kwargs: dict(net_arch=[256, 256], activation_fn=nn.Tanh, weight_init='truncated_normal')
    learning_rate: 0.001
    baseline: false
    baseline_learning_rate: 1.0e-05
    max_active_goals: 8
    batch_size: 2
    importance_weights: false
  env_kwargs: {}
  n_envs: 1
  device: cpu
  label: HPG-noIS
  config_key: sb3_hindsight/BitFlipping8-v0
seed: 7
versions:
  sb3_hindsight: 0.1.0
  stable_baselines3: 2.9.2
  torch: 2.13.0+cpu
  gymnasium: 1.4.0
  numpy: 2.4.6
git:
  revision: 4909ede84f4b57a729d17b6c289060df362cb6f7
  dirty: false
label: HPG-noIS
setting_hash: 02d3dd87d818
run_hash: 6d4ec603be90
