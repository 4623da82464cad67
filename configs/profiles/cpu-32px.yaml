# The cpu profile as every study in results/cpu before results/cpu/seeds48.md ran it:
# 32 x 32 maps, the aggregation driver at the same size, learned policies in fp32.
# Compose it after the profile:
#   hns eval --config configs/profiles/cpu.yaml --config configs/profiles/cpu-32px.yaml ...
# (studies/scale.yaml's baseline is this: the learning curve started from it.)
# Its PE-T was the paper's: compose configs/profiles/cpu-paper-pe-t.yaml too for PE-T runs.
observation:
  size: 32
collect:
  driver_size: 0
eval:
  precision: fp32
