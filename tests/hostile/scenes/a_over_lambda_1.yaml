# expect: 65 | swimmer.a_over_lambda: must be
kind: vacuum
time: {duration: 0.01}
swimmer: {a_over_lambda: 1}
