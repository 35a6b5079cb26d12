# expect: 65 | swimmer.frequency: must be
kind: vacuum
time: {duration: 0.01}
swimmer: {frequency: 1e300}
