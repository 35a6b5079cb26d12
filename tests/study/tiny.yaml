# The study test (tests/cli/test_study.py): 2 points x 2 seeds of the golden
# regression swim in the golden bed, at 16 Hz for one cycle after 0.02 s of
# held settling (the golden swim is one cycle at 8 Hz), at 12.5 steps per
# contact (half the golden scenes' cost; docs/stability.md: no error resolved
# against 100 steps on an eight-bed ensemble).
name: tiny
seeds: [1, 2]
stages:
  - name: beds
    scene: ../golden/bed.yaml
    set: {time.steps_per_contact: 12.5}
  - name: swims
    scene: ../golden/swim.yaml
    inputs: {bed.file: beds/bed.h5}
    set: {time.duration: 0.0835, swimmer.frequency: 16, time.steps_per_contact: 12.5,
          output.observables_interval: 0.002}
    grid: {swimmer.body: [uniform, tapered]}
compare:
  - {stage: swims, key: swimmer.body, a: tapered, b: uniform}
