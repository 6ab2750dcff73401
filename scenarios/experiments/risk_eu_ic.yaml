# uap_risk parameters of the (ic.) rows of Table 3: the preliminary collision check on the
# calibrated mean trajectory instead of every member's (mc., the default). Every other key keeps
# packages/uap_risk/config/risk.yaml's default.
risk:
  collision_check:
    eu_variant: ic
