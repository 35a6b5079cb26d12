# expect: {file}:4:1: YAML syntax error: end of sequence flow not found
kind: grains
time: [duration: 0.1
