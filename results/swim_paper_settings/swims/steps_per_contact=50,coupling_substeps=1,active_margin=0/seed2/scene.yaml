# Run swims/steps_per_contact=50,coupling_substeps=1,active_margin=0/seed2 of study 'swim_paper_settings' (/work/main/scenes/studies/swim_paper_settings.yaml), written by sandfish study.
# Run it alone with: sandfish run {study}/swims/steps_per_contact=50,coupling_substeps=1,active_margin=0/seed2/scene.yaml
kind: swim
time:
  duration: 1.05
  steps_per_contact: 50
bed:
  file: {study}/beds/base/seed2/bed.h5
swimmer:
  body: uniform
  a_over_lambda: 0.22
  frequency: 4.0
  position: [0.08, 0.075, 0]
  depth: 0.039
  actuation_start: 0.3
  coupling_substeps: 1
  active_margin: 0
output:
  observables_interval: 0.001
  thermo_interval: 0.01
  snapshot_interval: 0.05
  checkpoint_interval: 600
  dir: {study}/swims/steps_per_contact=50,coupling_substeps=1,active_margin=0/seed2
seed: 2
name: swim_paper_settings/swims/steps_per_contact=50,coupling_substeps=1,active_margin=0/seed2
