# Fig. 12 and Table 3: actuator power against frequency for both bodies, at
# the paper's scale, in one paper bed (as the paper: error bars from the
# fluctuations within a run, here the seeds of the beds once there are
# more). Five frequencies up to 4 Hz, each swimming about 1 s (whole cycles)
# after 0.3 s held: the durations are zipped with the frequencies. Plan:
#   build/sandfish study scenes/studies/power_vs_frequency.yaml --dry-run
name: power_vs_frequency
seeds: [1]
threads: 2
stages:
  - name: beds
    scene: ../bed_paper_fast.yaml  # docs/physics.md, 'A fast bed'
  - name: swims
    scene: ../swim_uniform.yaml
    inputs: {bed.file: beds/bed.h5}
    grid: {swimmer.body: [uniform, tapered]}
    zip:
      swimmer.frequency: [0.5, 1, 2, 3, 4]
      time.duration: [2.3, 1.3, 1.3, 1.3, 1.3]
