# td3 with the MPC safety filter (control/safety_filter.h) on top of td3's defaults (traffic has
# no per-env td3.yaml).
train:
  safety_filter: true
