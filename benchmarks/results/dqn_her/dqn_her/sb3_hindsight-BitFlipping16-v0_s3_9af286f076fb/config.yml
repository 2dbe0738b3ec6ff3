config:
  algo: dqn_her
  env_id: sb3_hindsight/BitFlipping16-v0
  seed: 3
  n_batches: 15000
  eval_freq: 150
  n_eval_episodes: 256
  n_episodes: 30000
  policy: MultiInputPolicy
  hyperparams:
    batch_size: 2
  dqn_kwargs:
    learning_rate: 0.001
    buffer_size: 480000
    learning_starts: 300
    batch_size: 256
    gamma: 0.98
    train_freq: 1
    gradient_steps: 1
    target_update_interval: 500
    exploration_fraction: 0.2
    exploration_initial_eps: 1.0
    exploration_final_eps: 0.02
    policy_kwargs:
      net_arch:
      - 256
      - 256
    replay_buffer_kwargs:
      n_sampled_goal: 4
      goal_selection_strategy: future
  replay_buffer_class: stable_baselines3.HerReplayBuffer
  training_reward: -1 per action, 0 on reaching the goal (MinusOneRewardWrapper)
  exploration_schedule: linear over episodes (EpisodeLinearSchedule)
  max_episode_steps: 16
  env_kwargs: {}
  n_envs: 1
  device: cpu
  label: DQN+HER
seed: 3
versions:
  sb3_hindsight: 0.1.0
  stable_baselines3: 2.9.2
  torch: 2.13.0+cpu
  gymnasium: 1.4.0
  numpy: 2.4.6
git:
  revision: 1d180e8bd37a048f4d27281eafab01fd0d30d3c3
  dirty: true
label: DQN+HER
setting_hash: 813d810f66a6
run_hash: 9af286f076fb
