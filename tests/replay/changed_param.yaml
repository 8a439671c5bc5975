# sim_short.yaml with one parameter changed: its replay must fail, naming the first difference.
extends: sim_short.yaml
name: changed_param
operators:
  pointing:
    params:
      backward_m: 0.25
