# PE-T as the paper trains it, composed after cpu.yaml: the cpu profile's studies made before
# its methods.pe-t block (seeds48, second-machine, guidance48, precision, pe-t-levers) replay with it.
methods:
  pe-t:
    train:
      team_frame: reference  # teammates' targets from the seeker's position now
      human_share: 0.5  # balanced fine-tuning batches
