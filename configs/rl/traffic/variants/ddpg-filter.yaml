# ddpg with the MPC safety filter (control/safety_filter.h) on top of ddpg's defaults (traffic has
# no per-env ddpg.yaml).
train:
  safety_filter: true
