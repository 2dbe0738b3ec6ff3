config:
  algo: dqn_her
  env_id: sb3_hindsight/EmptyRoom-v0
  seed: 3
  n_batches: 2200
  eval_freq: 22
  n_eval_episodes: 256
  n_episodes: 4400
  policy: MultiInputPolicy
  hyperparams:
    batch_size: 2
  dqn_kwargs:
    learning_rate: 0.001
    buffer_size: 136400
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
  max_episode_steps: 31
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
  revision: ae31691a684ed36e0cc5c8c0d29069824cb54365
  dirty: true
label: DQN+HER
setting_hash: f65205d258f9
run_hash: 9f54fc8062b6
