config:
  algo: dqn_her
  env_id: sb3_hindsight/FourRooms-v0
  seed: 2
  n_batches: 10000
  eval_freq: 100
  n_eval_episodes: 256
  n_episodes: 20000
  policy: MultiInputPolicy
  hyperparams:
    batch_size: 2
  dqn_kwargs:
    learning_rate: 0.001
    buffer_size: 620000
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
seed: 2
versions:
  sb3_hindsight: 0.1.0
  stable_baselines3: 2.9.2
  torch: 2.13.0+cpu
  gymnasium: 1.4.0
  numpy: 2.4.6
git:
  revision: 32cf397115531ba4d56e757a5e9f4043ee3ab070
  dirty: false
label: DQN+HER
setting_hash: 9655574d76d3
run_hash: f07ee1f44a58
