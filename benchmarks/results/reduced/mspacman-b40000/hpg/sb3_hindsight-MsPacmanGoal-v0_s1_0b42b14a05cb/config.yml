config:
  algo: hpg
  env_id: sb3_hindsight/MsPacmanGoal-v0
  seed: 1
  n_batches: 40000
  eval_freq: 400
  n_eval_episodes: 240
  policy: CnnPolicy
  hyperparams:
    policy_kwargs: dict(net_arch=[], weight_init='glorot')
    batch_size: 2
    learning_rate: 5.0e-05
    baseline: false
    max_active_goals: 8
  env_kwargs: {}
  n_envs: 1
  device: cpu
  label: null
  config_key: sb3_hindsight/MsPacmanGoal-v0
seed: 1
versions:
  sb3_hindsight: 0.1.0
  stable_baselines3: 2.9.2
  torch: 2.13.0+cpu
  gymnasium: 1.4.0
  numpy: 2.4.6
git:
  revision: 1898ca8be0077790a97de8baaf3ebb3f2ad84cf6
  dirty: false
label: HPG
setting_hash: 65f934ac10b4
run_hash: 0b42b14a05cb
