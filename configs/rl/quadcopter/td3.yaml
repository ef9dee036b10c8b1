# quadcopter, TD3: td3_defaults() with the settings of DDPG here.
off_policy:
  noise_std: 0.02          # exploration of every off-policy learner here
