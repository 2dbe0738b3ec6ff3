config:
  algo: hpg
  env_id: sb3_hindsight/FourRooms-v0
  seed: 1
  n_batches: 10000
  eval_freq: 100
  n_eval_episodes: 256
  policy: MultiInputPolicy
  hyperparams:
    policy_kwargs: dict(net_arch=[256, 256], activation_fn=nn.Tanh, weight_init='truncated_normal')
    learning_rate: 0.001
    baseline: false
    baseline_learning_rate: 0.0005
    max_active_goals: 8
    batch_size: 2
  env_kwargs: {}
  n_envs: 1
  device: cpu
  label: null
  config_key: sb3_hindsight/FourRooms-v0
seed: 1
versions:
  sb3_hindsight: 0.1.0
  stable_baselines3: 2.9.2
  torch: 2.13.0+cpu
  gymnasium: 1.4.0
  numpy: 2.4.6
git:
  revision: be9c8eab3d15413f100676b86155c488e2dcff20
  dirty: true
label: HPG
setting_hash: 09d1846a61f1
run_hash: 73df31ab1fe0
