# The runs scenarios/tune/tgelqr_bryson_mass_inertia.yaml tunes TG-ELQR's Bryson weights on: the
# paper lemniscate (docs/design.md §4) flown by the paper's TG-ELQR (docs/design.md §5.2), the
# plant's mass and each principal inertia scaled by independent N(1, 0.1) factors while the
# controller keeps the nominal Mambo as its model (as scenarios/sweeps/mass_inertia_mc.yaml, with
# fewer samples and another seed). 32 runs.
#
#   mambosim sweep scenarios/sweeps/tgelqr_mass_inertia_tuning.yaml --out sweeps/tgelqr_mass_inertia_tuning
name: tgelqr_mass_inertia_tuning
scenario: ../paper_lemniscate.yaml
controller: tgelqr
overrides:
  controller.model: nominal                      # the plant is perturbed, the controller's model is not
random:
  samples: 32
  seed: 710
  parameters:
    vehicle.mass: {scale: {normal: [1, 0.1]}}      # kg: 0.063 × N(1, 0.1)
    vehicle.inertia: {scale: {normal: [1, 0.1]}}   # kg·m²: each axis × its own N(1, 0.1)
