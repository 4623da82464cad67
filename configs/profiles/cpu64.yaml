# The cpu profile at 64 x 64: compose it after the profile (issue 65; studies/cpu64.yaml).
#   hns train --config configs/profiles/cpu.yaml --config configs/profiles/cpu64.yaml ...
# It changes training and the maps only: its datasets are the cpu profile's (scripts/pipeline cpu),
# the aggregation driver the same 32 x 32 IL-Long (collect.driver_size).
# Why each key: the scale curve of IL-Long at 32 x 32 (results/scale, training seeds 42-43,
# tuning seeds): 64 px +33.8 +- 5.0, dihedral augmentation +13.0 +- 5.7, 10 epochs +9.2 +- 5.4
# over the base, each a claim.
observation:
  size: 64
train:
  epochs: 10
  augment: dihedral
  # bf16 mixed precision: about 0.6 of an fp32 epoch's time on avx512_bf16 here; in play at
  # 48 x 48 it was level with fp32 (IL-Long -2.1 +- 4.3, PE-T -6.9 +- 4.4, neither a claim:
  # results/cpu/precision.md). fp32 where the CPU has no bf16 (auto).
  precision: auto
