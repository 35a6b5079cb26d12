# expect: 65 | swimmer.mass: must be
kind: vacuum
time: {duration: 0.01}
swimmer: {mass: 1e-300}
